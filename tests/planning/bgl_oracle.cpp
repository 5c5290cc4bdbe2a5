// The product search on Example 1 (experiments/worlds/example1.json) against Boost.Graph's
// algorithms on the views of tlmp/automata/bgl.hpp: the planner's product and policy for both
// cost models and several tasks, Tarjan's SCCs against boost::strong_components, the policy's
// costs and own-cycle costs against a BGL Dijkstra brute force (tests/support/bgl_oracle.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "support/bgl_oracle.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/bgl.hpp"
#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/planning/plan.hpp"

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace ob = tlmp::test::bgl;
namespace pl = tlmp::planning;

TEST_CASE("Example 1's product search agrees with Boost.Graph", "[bgl]") {
  const ab::Workspace w = ab::load_world(TLMP_BENCHMARKS_DIR "/../worlds/example1.json");
  const ab::Triangulation t = ab::triangulate(w, w.mesh);
  const std::string formula = GENERATE(as<std::string>{}, "F area1 & F area2 & F area3 & F area4",
                                       "G F area1 & G F area4", "G F area2 & G F area3 & G !area1",
                                       "F (area1 & F area3) & G !area4");
  const pl::CostModel cost = GENERATE(pl::CostModel::Hops, pl::CostModel::Length);
  const double beta = GENERATE(1.0, 2.5);
  CAPTURE(formula, cost == pl::CostModel::Hops ? "hops" : "length", beta);
  const auto phi = tlmp::logic::parse_formula_or_throw(formula);
  const au::Buchi b = au::translate(phi, pl::translate_options_for(t, phi));
  pl::PlanOptions options;
  options.cost = cost;
  options.beta = beta;
  options.optimal = true;  // the oracle's optimum at every product state
  const pl::Planner planner(t, b, *w.initial, options);
  const au::Product& a = planner.product();
  const au::LetteredSystem& d = planner.system();
  REQUIRE(planner.plan().satisfiable);

  const au::Sccs sccs = au::strongly_connected_components(a.graph);
  CHECK(ob::same_partition(sccs.component, ob::strong_components(au::bgl::ProductView(a))));
  const au::Sccs system = au::strongly_connected_components(d.graph);
  CHECK(ob::same_partition(system.component, ob::strong_components(au::bgl::SystemView(d))));

  const ob::PolicyOracle o = ob::policy_oracle(a, d, sccs, beta);
  const au::Policy& policy = planner.policy();
  std::size_t mismatched_costs = 0;
  std::size_t mismatched_cycles = 0;
  std::size_t own_cycles = 0;
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    mismatched_costs += !ob::near(policy.cost[p], o.cost[p]);
    if (policy.own_cycle_cost[p] != ob::kInf && !a.halting[p]) {
      ++own_cycles;
      mismatched_cycles += !ob::near(policy.own_cycle_cost[p], o.cycle[p]);
    }
  }
  CHECK(mismatched_costs == 0);
  CHECK(mismatched_cycles == 0);
  // The recurrences have cycle goals that keep their own cycles; the co-safe tasks halt.
  CHECK((own_cycles > 0) == (formula.rfind("G F", 0) == 0));
  // The plan's cost is the oracle's best over the initial states (up to the length model's
  // tie-breaking cost of 1e-10 of a crossing per step, which the plan's exact lengths drop).
  double best = ob::kInf;
  for (const au::ProductStateId p : a.initial) best = std::min(best, o.cost[p.index()]);
  CHECK(std::abs(planner.plan().cost - best) <= 1e-6 * std::max(1.0, best));
}
