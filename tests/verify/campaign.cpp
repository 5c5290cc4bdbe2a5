// Campaigns: safety conjuncts, random worlds, and a small campaign whose every case must pass
// its properties — the independent checkers agreeing on random worlds, formulas and
// adversaries. (The experiment's CSV, shards and summary are tested in tests/campaign.)
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <vector>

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
  const auto count = [&](auto predicate) {
    return static_cast<std::size_t>(std::count_if(results.begin(), results.end(), predicate));
  };
  CHECK(count([](const ve::CaseResult& r) { return r.skipped; }) < 6);
  // Seeds 4, 8, 12 are sampled; each one ran or was skipped (none untriangulable).
  CHECK(count([](const ve::CaseResult& r) { return r.mode == ve::CaseMode::Sampled && !r.untriangulable; }) == 3);
  std::size_t controllers = 0;
  for (const ve::CaseResult& r : results) controllers += r.controllers;
  CHECK(controllers > 0);
}
