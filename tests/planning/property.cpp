// Random formulas over a, b, c (LTL without next, the paper's fragment) on small random grid
// worlds — random labels, overlapping or not, random holes that may disconnect the free space:
// the Planner agrees with the explicit product (satisfiability and optimal cost, hops and
// length), its plan is a run of B whose label word satisfies the formula under logic::evaluate,
// and the brute-force enumeration of the FTS's lassos never finds a satisfying lasso the
// Planner misses.
#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <random>
#include <string>
#include <vector>

#include "planning/support.hpp"
#include "support/property.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/planning/plan.hpp"

using namespace planning_test;

namespace {

struct World {
  GridSpec spec;
  std::size_t start = 0;
};

/// A random world from an engine (RapidCheck's own ranges shrink towards tiny worlds and
/// trivial formulas at small sizes; the seed keeps every case reproducible).
World random_world(std::mt19937_64& rng) {
  auto in = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  World w;
  w.spec.width = in(1, 3);
  w.spec.height = in(1, 2);
  const std::size_t n = 2 * static_cast<std::size_t>(w.spec.width * w.spec.height);
  const bool overlaps = in(0, 2) == 0;
  const std::vector<Names> choices =
      overlaps ? std::vector<Names>{{}, {}, {"a"}, {"b"}, {"c"}, {"a", "b"}, {"b", "c"}}
               : std::vector<Names>{{}, {}, {"a"}, {"b"}, {"c"}};
  for (std::size_t k = 0; k < n; ++k) {
    w.spec.labels.push_back(choices[static_cast<std::size_t>(in(0, static_cast<int>(choices.size()) - 1))]);
  }
  w.spec.removed.assign(n, false);
  const int holes = n > 4 ? in(0, 2) : 0;
  for (int h = 0; h < holes; ++h) w.spec.removed[static_cast<std::size_t>(in(0, static_cast<int>(n) - 1))] = true;
  std::size_t kept = 0;
  for (bool r : w.spec.removed) kept += r ? 0 : 1;
  w.start = static_cast<std::size_t>(in(0, static_cast<int>(kept) - 1));
  return w;
}

}  // namespace

TEST_CASE("random formulas on random worlds") {
  tlmp::test::check_property("plans agree with the oracles", 200, [] {
    const std::uint64_t seed = *rc::gen::noShrink(rc::gen::arbitrary<std::uint64_t>());
    std::mt19937_64 rng(seed);
    const World w = random_world(rng);
    const std::size_t size = std::uniform_int_distribution<std::size_t>(4, 12)(rng);
    const lg::Formula phi = lg::random_formula(rng, {"a", "b", "c"}, size, lg::OperatorWeights::ltl_without_next());
    RC_PRE(!phi.is_constant());
    const ab::Triangulation t = grid_world(w.spec);
    RC_TAG(t.disjoint_regions() ? "disjoint" : "overlapping");
    RC_LOG() << lg::to_string(phi) << " from triangle " << w.start << " of " << t.num_triangles() << '\n';
    const au::Buchi b = au::translate(phi, pl::translate_options_for(t, phi));
    const ab::Point x0 = centroid(t, w.start);
    const ab::TriangleId q0(static_cast<std::uint32_t>(w.start));

    const pl::Planner hops(t, b, x0);
    const ExplicitProduct a = explicit_product(hops_system(t, w.start), b);
    const double oracle = optimal_cost(a, a.first, 1.0);
    RC_TAG(oracle < kInf ? "satisfiable" : "unsatisfiable");
    RC_ASSERT(hops.plan().satisfiable == (oracle < kInf));
    constexpr int kBound = 5;
    const WalkOracle walks = enumerate_lassos(t, w.start, phi, kBound);
    if (walks.satisfiable) RC_ASSERT(hops.plan().satisfiable);
    if (!hops.plan().satisfiable) {
      RC_ASSERT(hops.plan().diagnosis.has_value());
      RC_ASSERT(!hops.plan().diagnosis->message.empty());
      return;
    }
    RC_ASSERT(hops.plan().cost == oracle);
    const auto problem = invalid_run(t, b, hops.plan(), q0);
    if (problem) RC_LOG() << *problem << '\n';
    RC_ASSERT(!problem);
    RC_ASSERT(lg::evaluate(phi, plan_word(t, hops.plan())));
    if (hops.plan().cost <= kBound) {
      RC_ASSERT(walks.satisfiable);
      RC_ASSERT(walks.best <= hops.plan().cost);
    }

    pl::PlanOptions options;
    options.cost = pl::CostModel::Length;
    const pl::Planner length(t, b, x0, options);
    const ExplicitProduct c = explicit_product(length_system(t, w.start, x0), b);
    RC_ASSERT(length.plan().satisfiable);
    RC_ASSERT(std::abs(length.plan().cost - optimal_cost(c, c.first, 1.0)) <= 1e-7 * (1 + length.plan().cost));
    RC_ASSERT(!invalid_run(t, b, length.plan(), q0));
    RC_ASSERT(lg::evaluate(phi, plan_word(t, length.plan())));
  });
}
