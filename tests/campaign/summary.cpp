// The campaign's summary (experiments/campaign/summary.hpp): the counts follow the rows, and
// the Markdown table shows them.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "summary.hpp"

namespace ca = tlmp::campaign;
namespace ve = tlmp::verify;

TEST_CASE("summaries count what the rows say") {
  ve::CaseResult a;
  a.seed = 1, a.accepted = true, a.certified = true, a.discrete = true, a.formula = "G !r1 & F r2";
  a.continuous_entered = a.continuous_closed = a.discrete_continuous_agree = true;
  a.robustness = 0.25;
  ve::CaseResult b = a;
  b.seed = 2, b.mode = ve::CaseMode::Sampled, b.missed_transitions = 3, b.unseen_safety_violation = true;
  b.continuous_closed = false;
  ve::CaseResult c;
  c.seed = 3, c.skipped = true;
  ve::CaseResult d = a;
  d.seed = 4, d.failure = "x", d.robustness = -1;
  ve::CaseResult e;
  e.seed = 5, e.untriangulable = true, e.failure_note = "mesh refinement failed";
  const ca::CampaignSummary s = ca::summarize({a, b, c, d, e});
  CHECK(s.cases == 5);
  CHECK(s.untriangulable == 1);
  CHECK(s.untriangulable_seeds == std::vector<std::uint64_t>{5});
  CHECK(s.skipped == 1);
  CHECK(s.failed == 1);
  CHECK(s.failed_seeds == std::vector<std::uint64_t>{4});
  CHECK(s.event_driven == 2);
  CHECK(s.sampled == 1);
  CHECK(s.closed_entered_differ == 1);
  CHECK(s.sampled_missed == 1);
  CHECK(s.unseen_safety_violations == 1);
  CHECK(s.sampled_with_safety == 1);
  CHECK(s.min_robustness == -1);
  const std::string table = ca::summary_table(s);
  CHECK_THAT(table, Catch::Contains("| **failed properties** | **1** |"));
  CHECK_THAT(table, Catch::Contains("| ran: event-driven / sampled | 2 / 1 |"));
  CHECK_THAT(table, Catch::Contains("(TriangulationError) | 1 (seeds 5) |"));
}

TEST_CASE("the mode table counts each mode and period apart") {
  ve::CaseResult event;
  event.seed = 1, event.accepted = true, event.continuous_entered = true, event.formula = "F r1";
  ve::CaseResult plain = event;
  plain.seed = 2, plain.mode = ve::CaseMode::Sampled, plain.sample_dt = 2, plain.formula = "F r1 & G !r2";
  plain.accepted = false, plain.continuous_entered = false, plain.missed_transitions = 4;
  plain.unseen_safety_violation = true, plain.no_progress = true;
  ve::CaseResult safe = event;
  safe.seed = 3, safe.mode = ve::CaseMode::SafeSampled, safe.sample_dt = 2, safe.formula = "F r1 & G !r2";
  ve::CaseResult safe_fast = safe;
  safe_fast.seed = 4, safe_fast.sample_dt = 0.25;
  const ca::CampaignSummary s = ca::summarize({event, plain, safe, safe_fast});
  CHECK(s.safe_sampled == 2);
  CHECK(s.by_mode.size() == 4);
  const ca::ModeCounts& p = s.by_mode.at({ve::CaseMode::Sampled, 2.0});
  CHECK(p.ran == 1);
  CHECK(p.accepted == 0);
  CHECK(p.missed == 1);
  CHECK(p.no_progress == 1);
  CHECK(p.with_safety == 1);
  CHECK(p.unseen_safety_violations == 1);
  const std::string table = ca::mode_table(s);
  CHECK_THAT(table, Catch::Contains("| plain sampled | 2 | 1 | 0 (0.0 %) | 0 (0.0 %) | 1 | 1 | 1 / 1 (100.0 %) |"));
  CHECK_THAT(table, Catch::Contains("| safe sampled | 0.25 | 1 | 1 (100.0 %) |"));
  CHECK_THAT(ca::summary_table(s), Catch::Contains("| ran: safe sampled | 2 |"));
}
