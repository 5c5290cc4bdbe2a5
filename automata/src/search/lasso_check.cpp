#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "tlmp/automata/product_search.hpp"

#include "common.hpp"

namespace tlmp::automata {

using search_detail::is_halting_goal;

bool is_accepting_product_lasso(const Product& a, const ProductLasso& lasso,
                                std::optional<ProductStateId> from) {
  const std::size_t n = a.num_states();
  if (lasso.cycle.empty()) return false;
  const auto valid = [&](ProductStateId p) { return p.index() < n; };
  if (!std::ranges::all_of(lasso.prefix, valid) || !std::ranges::all_of(lasso.cycle, valid)) {
    return false;
  }
  const auto edge = [&](ProductStateId p, ProductStateId p2) {
    const auto successors = a.graph.successors(p.value());
    return std::ranges::find(successors, p2.value()) != successors.end();
  };
  const ProductStateId start = lasso.prefix.empty() ? lasso.cycle.front() : lasso.prefix.front();
  if (from ? start != *from : std::ranges::find(a.initial, start) == a.initial.end()) return false;
  for (std::size_t i = 0; i + 1 < lasso.prefix.size(); ++i) {
    if (!edge(lasso.prefix[i], lasso.prefix[i + 1])) return false;
  }
  if (!lasso.prefix.empty() && !edge(lasso.prefix.back(), lasso.cycle.front())) return false;
  if (lasso.halts) {
    return lasso.cycle.size() == 1 && is_halting_goal(a, lasso.cycle.front().value());
  }
  for (std::size_t i = 0; i < lasso.cycle.size(); ++i) {
    if (!edge(lasso.cycle[i], lasso.cycle[(i + 1) % lasso.cycle.size()])) return false;
  }
  return std::ranges::any_of(lasso.cycle, [&](ProductStateId p) { return a.accepting[p.index()]; });
}

}  // namespace tlmp::automata
