#pragma once
/// \file
/// Private to automata/: graph operations for callers that have already validated their input.

#include "tlmp/automata/graph.hpp"

namespace tlmp::automata::detail {

/// reversed(g) without check_csr, for a graph the caller has checked (offsets from 0 to
/// targets.size(), nondecreasing, every target a vertex): the product search validates its
/// product once, and a second O(|V| + |E|) pass here would cost a tenth of the search.
CsrGraph reversed_unchecked(const CsrGraph& g);

}  // namespace tlmp::automata::detail
