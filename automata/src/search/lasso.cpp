#include <cstddef>
#include <cstdint>
#include <optional>
#include <ranges>
#include <stdexcept>
#include <vector>

#include "tlmp/automata/product_search.hpp"

#include "checks.hpp"
#include "common.hpp"
#include "edge_costs.hpp"
#include "path_search.hpp"

namespace tlmp::automata {

using namespace search_detail;

std::optional<ProductLasso> best_lasso(const Product& a, const LetteredSystem& d,
                                       const Policy& policy, const SearchOptions& options,
                                       std::optional<ProductStateId> from) {
  check_options(options);
  // Only the states the lasso visits are checked one by one (a co-safe lasso is a walk of the
  // policy); the whole product only when a cycle has to be searched.
  check_product_shape(a, d);
  const std::size_t n = a.num_states();
  if (policy.next.size() != n || policy.cost.size() != n || policy.own_cycle_cost.size() != n) {
    bad_input("the Policy does not belong to this product (" + str(policy.next.size()) +
              " entries for " + str(n) + " states)");
  }
  std::uint32_t start = kNone;
  if (from) {
    if (from->index() >= n) bad_input("best_lasso from state " + str(from->index()) + " of " + str(n));
    start = from->value();
  } else {
    for (const std::uint32_t p : a.initial | std::views::transform(&ProductStateId::value)) {
      if (start == kNone || policy.cost[p] < policy.cost[start] ||
          (policy.cost[p] == policy.cost[start] && p < start)) {
        start = p;
      }
    }
  }
  if (start == kNone || !policy.can_accept(ProductStateId(start))) return std::nullopt;

  const EdgeCosts costs(a, d);
  ProductLasso lasso;
  std::uint32_t p = start;
  check_system_state(a, d, p);
  while (policy.own_cycle_cost[p] == kInfinity) {
    const std::uint32_t next = policy.next[p].value();
    if (next == kNone || next >= n || lasso.prefix.size() >= n) {
      throw std::logic_error("best_lasso: the policy from state " + str(start) +
                             " does not lead to a goal");
    }
    check_system_state(a, d, next);
    lasso.prefix.push_back(ProductStateId(p));
    lasso.prefix_cost += costs.edge(p, next);
    p = next;
  }
  if (is_halting_goal(a, p)) {
    lasso.cycle = {ProductStateId(p)};
    lasso.halts = true;
    lasso.cycle_cost = costs.halt(p);
  } else {
    // The cycle starts with the policy's step from p, the first step of the shortest cycle
    // feedback_policy found, and returns by a shortest path: the same cost, whichever of the
    // equally short returns the search picks.
    check_product(a, d);
    const std::uint32_t first = policy.next[p].value();
    if (first >= n) {
      throw std::logic_error("best_lasso: goal " + str(p) + " has no step on its cycle");
    }
    lasso.cycle = {ProductStateId(p)};
    lasso.cycle_cost = costs.edge(p, first);
    if (first != p) {
      WorkBudget budget(options.max_cycle_work);
      PathSearch search(a, nullptr, costs, budget);
      const double back = search.run(first, p);
      if (back == kInfinity) {
        throw std::logic_error("best_lasso: the cycle of goal " + str(p) + " does not return");
      }
      const std::vector<std::uint32_t> path = search.states();
      for (const std::uint32_t v : path) lasso.cycle.push_back(ProductStateId(v));
      lasso.cycle_cost += back;
    }
  }
  lasso.cost = lasso.prefix_cost + options.beta * lasso.cycle_cost;
  return lasso;
}
}  // namespace tlmp::automata
