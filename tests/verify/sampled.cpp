// Safe sampled supervision (docs/hybrid.md, "Safe sampled supervision") on random worlds, open
// and narrow, random satisfiable tasks and random sampling periods: no transition is missed, the
// run completes, and φ holds on the observed word (logic::evaluate) and on the trajectory under
// the continuous semantics (verify_trajectory) — the campaign's SafeSampled case properties.
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>

#include "support/property.hpp"
#include "tlmp/verify/campaign.hpp"

namespace ve = tlmp::verify;

TEST_CASE("safe sampling misses nothing and satisfies φ on random worlds, tasks and periods") {
  tlmp::test::check_property("safe sampled cases pass", 30, [] {
    ve::CampaignOptions options;
    options.sampled_every = 2;
    options.safe_sampled = true;
    options.world.narrow = 0.5;
    options.numerical_certificate = false;
    options.sample_dt = *rc::gen::element(0.1, 0.25, 0.5, 1.0, 2.0, 4.0);
    // Odd seeds are the safe sampled cases (seed % sampled_every == 1).
    const std::uint64_t seed = 2 * *rc::gen::inRange<std::uint64_t>(0, 1'000'000) + 1;
    const ve::CaseResult r = ve::run_case(seed, options);
    RC_LOG() << "seed " << seed << " dt " << options.sample_dt << ": " << r.formula << " — " << r.failure
             << r.failure_note;
    RC_ASSERT(r.mode == ve::CaseMode::SafeSampled);
    RC_ASSERT(r.sample_dt == options.sample_dt);
    RC_PRE(!r.skipped && !r.untriangulable);
    RC_ASSERT(r.teleports == 0u);
    RC_ASSERT(r.missed_transitions == 0u);
    RC_ASSERT(r.accepted);
    RC_ASSERT(r.discrete);
    RC_ASSERT(r.continuous_entered);
    RC_ASSERT(r.passed());
  });
}

TEST_CASE("narrow worlds are corridor grids of many small triangles") {
  ve::RandomWorldOptions options;
  options.narrow = 1;
  std::mt19937_64 rng(7);
  const auto w = ve::random_world(rng, options);
  CHECK(w.name == "narrow");
  CHECK(w.holes.size() >= 4);
  for (const auto& hole : w.holes) CHECK(hole.size() == 4);
}
