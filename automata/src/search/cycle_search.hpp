#pragma once
/// \file
/// Private to the product search: the goals' own cycles (a shortest cycle through each
/// accepting state on a cycle, by A* on several threads under one work budget).

#include <cstdint>
#include <vector>

#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"

#include "edge_costs.hpp"
#include "path_search.hpp"

namespace tlmp::automata::search_detail {

/// The A* bounds of the cycle searches: every state's distance to the nearest cycle goal (a
/// multi-source backward search over all of them; +infinity where none is reachable), a lower
/// bound on its distance to any one goal and consistent, being a distance; and its SCC. When
/// `nearest` is given it receives, per state, the goal that distance leads to (the first goal
/// whose search front reached it; kNone where none is reachable).
std::vector<GoalBound> goal_bounds(const Product& a, const Sccs& sccs,
                                   const CsrGraph& predecessors, const EdgeCosts& costs,
                                   const std::vector<std::uint32_t>& cycle_goals,
                                   std::vector<std::uint32_t>* nearest = nullptr);

/// Each cycle goal's own cycle: its shortest cycle (PathSearch::cycle), its first step and its
/// value β × cost. The searches are independent, so the threads take goals in turn from a
/// shared counter, each with its own scratch arrays, and write only their goals' entries: a
/// goal's search is the same whichever thread runs it, and so is the policy. The first error
/// (SearchLimit when the shared budget is spent) stops the others and is rethrown. The
/// relaxations are counted in `budget`.
void find_goal_cycles(const Product& a, const Sccs& sccs, const EdgeCosts& costs,
                      const std::vector<GoalBound>& bounds,
                      const std::vector<std::uint32_t>& cycle_goals, const SearchOptions& options,
                      WorkBudget& budget, Policy& policy);

}  // namespace tlmp::automata::search_detail
