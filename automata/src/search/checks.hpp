#pragma once
/// \file
/// Private to the product search: validation of its input (std::invalid_argument with a
/// message naming the bad field), cheap checks first so that a lasso read off a policy does not
/// pay for a pass over all of A.

#include <cstdint>

#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"

namespace tlmp::automata::search_detail {

/// The sizes the search relies on (O(|initial| + |D|)); a mismatch would otherwise index out
/// of bounds.
void check_product_shape(const Product& a, const LetteredSystem& d);

/// Product state p's system state is Start or one of D's.
void check_system_state(const Product& a, const LetteredSystem& d, std::uint32_t p);

/// check_product_shape, then every state and edge (O(|A|)): what a search over all of A relies
/// on.
void check_product(const Product& a, const LetteredSystem& d);

/// The Sccs have one component per state of `a`, numbered below their count.
void check_sccs(const Product& a, const Sccs& sccs);

/// β is finite and nonnegative.
void check_options(const SearchOptions& options);

}  // namespace tlmp::automata::search_detail
