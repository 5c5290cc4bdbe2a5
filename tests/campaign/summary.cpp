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
