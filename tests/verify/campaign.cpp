// Campaigns: shards, CSV, random worlds, and a small campaign whose every case
// must pass its properties — the independent checkers agreeing on random worlds, formulas and
// adversaries.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/property.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/verify/campaign.hpp"

namespace ab = tlmp::abstraction;
namespace lo = tlmp::logic;
namespace ve = tlmp::verify;

namespace {

/// Two closed boxes share boundary points (touch or overlap).
bool boxes_meet(const ab::Polygon& a, const ab::Polygon& b) {
  const auto lo_hi = [](const ab::Polygon& p, int axis) {
    double lo = p[0][axis], hi = p[0][axis];
    for (const ab::Point& v : p) lo = std::min(lo, v[axis]), hi = std::max(hi, v[axis]);
    return std::pair{lo, hi};
  };
  for (int axis : {0, 1}) {
    const auto [alo, ahi] = lo_hi(a, axis);
    const auto [blo, bhi] = lo_hi(b, axis);
    if (ahi < blo || bhi < alo) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("shards are disjoint and cover the seed range") {
  tlmp::test::check_property("shard ranges partition [seed0, seed0 + count)", 200, [] {
    const auto seed0 = *rc::gen::inRange<std::uint64_t>(0, 1'000'000);
    const auto count = *rc::gen::inRange<std::uint64_t>(0, 5'000);
    const auto n = *rc::gen::inRange<std::size_t>(1, 64);
    std::uint64_t next = seed0;
    std::uint64_t smallest = UINT64_MAX, largest = 0;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto [first, last] = ve::shard_range(seed0, count, k, n);
      RC_ASSERT(first == next);  // contiguous, in order, no overlap
      RC_ASSERT(first <= last);
      smallest = std::min(smallest, last - first);
      largest = std::max(largest, last - first);
      next = last;
    }
    RC_ASSERT(next == seed0 + count);
    RC_ASSERT(largest - smallest <= 1);
  });
  CHECK_THROWS_WITH(ve::shard_range(1, 10, 0, 3), Catch::Contains("1 <= K <= N"));
  CHECK_THROWS_WITH(ve::shard_range(1, 10, 4, 3), Catch::Contains("1 <= K <= N"));
  // Huge ranges do not overflow.
  const auto [first, last] = ve::shard_range(0, UINT64_MAX, 2, 2);
  CHECK(first == UINT64_MAX / 2);
  CHECK(last == UINT64_MAX);
}

TEST_CASE("CSV rows read back to the same results") {
  tlmp::test::check_property("parse_csv(csv_row(r)) == r", 100, [] {
    ve::CaseResult r;
    r.seed = *rc::gen::arbitrary<std::uint64_t>();
    r.mode = *rc::gen::element(ve::CaseMode::EventDriven, ve::CaseMode::Sampled);
    r.formula = *rc::gen::element<std::string>("F r1 & G !r2", "\"quoted\" U r3", "a, b", "");
    r.triangles = *rc::gen::inRange<std::size_t>(0, 100000);
    r.teleports = *rc::gen::inRange<std::size_t>(0, 10);
    r.accepted = *rc::gen::arbitrary<bool>();
    r.continuous_closed = *rc::gen::arbitrary<bool>();
    r.unseen_safety_violation = *rc::gen::arbitrary<bool>();
    r.robustness = *rc::gen::element(-0.125, 0.0, 1.0 / 3.0, 1e-300);
    r.seconds = *rc::gen::element(0.0, 0.1, 12.5);
    r.failure = *rc::gen::element<std::string>("", "a, \"b\"; c");
    r.untriangulable = *rc::gen::arbitrary<bool>();
    r.failure_note = *rc::gen::element<std::string>("", "mesh refinement failed (CGAL: n == zone.fh)");
    const std::vector<ve::CaseResult> back = ve::parse_csv(ve::csv_header() + ve::csv_row(r), "x.csv");
    RC_ASSERT(back.size() == 1u);
    const ve::CaseResult& b = back[0];
    RC_ASSERT(b.seed == r.seed);
    RC_ASSERT(b.mode == r.mode);
    RC_ASSERT(b.formula == r.formula);
    RC_ASSERT(b.triangles == r.triangles);
    RC_ASSERT(b.teleports == r.teleports);
    RC_ASSERT(b.accepted == r.accepted);
    RC_ASSERT(b.continuous_closed == r.continuous_closed);
    RC_ASSERT(b.unseen_safety_violation == r.unseen_safety_violation);
    RC_ASSERT(b.robustness == r.robustness);
    RC_ASSERT(b.seconds == r.seconds);
    RC_ASSERT(b.failure == r.failure);
    RC_ASSERT(b.untriangulable == r.untriangulable);
    RC_ASSERT(b.failure_note == r.failure_note);
  });
}

TEST_CASE("malformed CSV rows are rejected with their line") {
  const std::string good = ve::csv_row(ve::CaseResult{});
  CHECK_THROWS_WITH(ve::parse_csv(ve::csv_header() + "1,event,x\n", "a.csv"),
                    Catch::Contains("a.csv:2:") && Catch::Contains("fields"));
  // The `skipped` flag (9th field) set to 7. The default row's formula is "" (no comma).
  std::vector<std::string> fields;
  std::stringstream row(good.substr(0, good.size() - 1));
  for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
  REQUIRE(fields.size() == 26);
  fields[8] = "7";
  std::string bad_flag;
  for (const std::string& field : fields) bad_flag += (bad_flag.empty() ? "" : ",") + field;
  CHECK_THROWS_WITH(ve::parse_csv(bad_flag, "b.csv"), Catch::Contains("b.csv:1:"));
  CHECK_THROWS_WITH(ve::parse_csv("\"open,quote\n", "c.csv"), Catch::Contains("c.csv:1:"));
}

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
  const ve::CampaignSummary s = ve::summarize({a, b, c, d, e});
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
  const std::string table = ve::summary_table(s);
  CHECK_THAT(table, Catch::Contains("| **failed properties** | **1** |"));
  CHECK_THAT(table, Catch::Contains("| ran: event-driven / sampled | 2 / 1 |"));
  CHECK_THAT(table, Catch::Contains("(TriangulationError) | 1 (seeds 5) |"));
}

TEST_CASE("safety conjuncts are the top-level syntactic safety conjuncts") {
  const auto names = [](const std::string& text) {
    std::set<std::string> out;
    for (lo::Formula f : ve::safety_conjuncts(lo::parse_formula_or_throw(text))) out.insert(lo::to_string(f));
    return out;
  };
  CHECK(names("G F a & G F b & G !c") == std::set<std::string>{"G!c"});
  CHECK(names("F a & F b").empty());
  CHECK(names("G !c") == std::set<std::string>{"G!c"});
  CHECK(names("a & G(a -> b)").size() == 1);  // the boolean conjunct `a` is not a safety part
}

TEST_CASE("random worlds are valid, reproducible and varied") {
  std::size_t with_holes = 0, with_touching = 0, starts_in_regions = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    INFO("seed " << seed);
    std::mt19937_64 rng(seed), again(seed);
    const ab::Workspace w = ve::random_world(rng);
    const ab::Workspace w2 = ve::random_world(again);
    REQUIRE(w.regions.size() == w2.regions.size());
    CHECK(w.holes.size() == w2.holes.size());
    CHECK(w.initial == w2.initial);
    REQUIRE(w.initial);
    CHECK(ab::free_space_contains(w, *w.initial));
    bool starts_in_region = false;
    for (std::size_t r = 0; r < w.regions.size(); ++r) {
      starts_in_region = starts_in_region || ab::region_contains(w, r, *w.initial);
      CHECK(w.regions[r].name == "r" + std::to_string(r + 1));
    }
    starts_in_regions += starts_in_region;
    CHECK(w.regions.size() >= 2);
    CHECK(w.regions.size() <= 4);
    with_holes += !w.holes.empty();
    bool touching = false;
    for (std::size_t i = 0; i < w.regions.size(); ++i) {
      for (std::size_t j = i + 1; j < w.regions.size(); ++j) {
        touching = touching || boxes_meet(w.regions[i].polygon, w.regions[j].polygon);
      }
    }
    with_touching += touching;
    // Free space is connected: one polygon with holes.
    CHECK(w.free_space.size() == 1);
  }
  CHECK(with_holes >= 20);
  CHECK(with_touching >= 5);
  // start_in_region = 0.25: some starts inside a region, most outside.
  CHECK(starts_in_regions >= 3);
  CHECK(starts_in_regions <= 20);
}

TEST_CASE("a small campaign passes every property") {
  // Seeds 1..12 (every 4th sampled); the closing note's campaign of 1,000+ cases is
  // experiments/campaign. Each case is a full plan, closed loop and check.
  ve::CampaignOptions options;
  std::vector<ve::CaseResult> results;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    results.push_back(ve::run_case(seed, options));
    const ve::CaseResult& r = results.back();
    INFO("seed " << seed << " formula " << r.formula << ": " << r.failure);
    CHECK(r.passed());
    if (seed == 1) CHECK(ve::run_case(seed, options).formula == r.formula);  // reproducible
  }
  const ve::CampaignSummary s = ve::summarize(results);
  CHECK(s.cases == 12);
  CHECK(s.skipped < 6);
  const auto sampled_skipped = std::count_if(results.begin(), results.end(), [](const ve::CaseResult& r) {
    return r.skipped && r.mode == ve::CaseMode::Sampled;
  });
  CHECK(s.sampled == 3 - static_cast<std::size_t>(sampled_skipped));
  CHECK(s.controllers > 0);
}
