#pragma once
/// \file
/// Private to the product search: the values and successors of every state once the goals'
/// own values are known — one multi-source backward shortest-path pass from the goals
/// (breadth-first level by level for the hops model, else Dijkstra on a bucket or binary-heap
/// queue), then the Start states.

#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"

#include "common.hpp"
#include "edge_costs.hpp"

namespace tlmp::automata::search_detail {

/// On entry policy holds the goals' own values (cost, next, own_cycle_cost); fills in every
/// other state's optimal value and successor (ties to the smaller id; a goal keeps its own
/// value unless a path through another goal is strictly cheaper), the Start states last.
void distances_to_goals(const Product& a, const LetteredSystem& d, const EdgeCosts& costs,
                        LazyPredecessors& predecessors, Policy& policy);

}  // namespace tlmp::automata::search_detail
