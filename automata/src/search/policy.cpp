#include <cstddef>
#include <cstdint>
#include <vector>

#include "tlmp/automata/product_search.hpp"

#include "checks.hpp"
#include "common.hpp"
#include "cycle_search.hpp"
#include "edge_costs.hpp"
#include "goal_distances.hpp"
#include "goal_selection.hpp"

namespace tlmp::automata {

namespace {

using namespace search_detail;

/// feedback_policy on checked input; `sccs` is null only when no accepting state lacks the
/// stutter loop, so that there are no cycle goals to find.
Policy policy_of(const Product& a, const LetteredSystem& d, const Sccs* sccs,
                 const SearchOptions& options) {
  const EdgeCosts costs(a, d);
  const std::size_t n = a.num_states();
  Policy policy;
  policy.next.assign(n, kNoProductState);
  policy.cost.assign(n, kInfinity);
  policy.own_cycle_cost.assign(n, kInfinity);

  LazyPredecessors predecessors(a);
  // The goals' own values V(g) = β × (halt cost, or shortest cycle cost).
  std::vector<std::uint32_t> cycle_goals;
  for (std::uint32_t p = 0; p < n; ++p) {
    if (is_halting_goal(a, p)) {
      policy.own_cycle_cost[p] = costs.halt(p);
      policy.next[p] = ProductStateId(p);
      policy.cost[p] = options.beta * policy.own_cycle_cost[p];
    } else if (sccs != nullptr && is_cycle_goal(a, *sccs, p) && !is_start(a, p)) {
      cycle_goals.push_back(p);
    }
  }
  if (!cycle_goals.empty()) {
    WorkBudget budget(options.max_cycle_work);
    if (options.optimal) {
      const std::vector<GoalBound> bounds =
          goal_bounds(a, *sccs, predecessors.get(), costs, cycle_goals);
      find_goal_cycles(a, *sccs, costs, bounds, cycle_goals, options, budget, policy);
    } else {
      std::vector<std::uint32_t> nearest;
      const std::vector<GoalBound> bounds =
          goal_bounds(a, *sccs, predecessors.get(), costs, cycle_goals, &nearest);
      find_selected_goal_cycles(a, *sccs, costs, bounds, nearest, cycle_goals, options, budget,
                                policy);
    }
    policy.cycle_work = budget.spent();
  }
  distances_to_goals(a, d, costs, predecessors, policy);
  return policy;
}

}  // namespace

bool needs_sccs(const Product& a) {
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    // `&` rather than `&&`: the one branch is taken only at the answer, where a short circuit
    // would mispredict at every accepting state (every |S|-th one in the (q, s) order).
    if (a.accepting[p] & !a.halting[p] && !is_start(a, p)) return true;
  }
  return false;
}

Policy feedback_policy(const Product& a, const LetteredSystem& d, const Sccs& sccs,
                       const SearchOptions& options) {
  check_options(options);
  check_product(a, d);
  check_sccs(a, sccs);
  return policy_of(a, d, &sccs, options);
}

Policy halting_policy(const Product& a, const LetteredSystem& d, const SearchOptions& options) {
  check_options(options);
  check_product(a, d);
  if (needs_sccs(a)) {
    bad_input("halting_policy: the product has accepting states without a stutter "
              "loop, so the SCCs are needed to find the accepting cycles");
  }
  return policy_of(a, d, nullptr, options);
}
}  // namespace tlmp::automata
