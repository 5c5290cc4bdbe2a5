#pragma once
/// \file
/// Private to the product search: the goals whose cycles the default mode searches (not
/// SearchOptions::optimal) — one per loop of the "nearest next accepting state" rule, then the
/// candidates the lower bounds leave — and their searches.

#include <cstdint>
#include <vector>

#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"

#include "edge_costs.hpp"
#include "path_search.hpp"

namespace tlmp::automata::search_detail {

/// Searches the cycles of the selected goals among `cycle_goals` (policy as find_goal_cycles
/// leaves it for them; the other cycle goals keep no own value) and sets
/// policy.optimal_from_initial. On entry policy holds the halting goals' values; `bounds` and
/// `nearest` are goal_bounds' distances and nearest goals over all of `cycle_goals`.
void find_selected_goal_cycles(const Product& a, const Sccs& sccs, const EdgeCosts& costs,
                               const std::vector<GoalBound>& bounds,
                               const std::vector<std::uint32_t>& nearest,
                               const std::vector<std::uint32_t>& cycle_goals,
                               const SearchOptions& options, WorkBudget& budget, Policy& policy);

}  // namespace tlmp::automata::search_detail
