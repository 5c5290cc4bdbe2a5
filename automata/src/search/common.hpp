#pragma once
/// \file
/// Private to the product search: the constants and state predicates every part of it shares
/// (the goals of a lasso, product_search.hpp's objective).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"

#include "../graph_detail.hpp"

namespace tlmp::automata::search_detail {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// The raw value of kNoProductState: the internals run on raw ids (CsrGraph's), and wrap them
/// as ProductStateId where they enter the Policy.
inline constexpr std::uint32_t kNone = kNoProductState.value();
inline constexpr std::uint32_t kStart = Product::kStart;

/// Integral costs up to this bound use Dial's bucket queue: its pop scans at most this many
/// buckets, so beyond it a binary heap is the better queue.
inline constexpr double kMaxBucketEdgeCost = 256;
/// Integral distances stay exact in a double below 2^53.
inline constexpr double kMaxExactInteger = 9007199254740992.0;

/// Throws std::invalid_argument("product search: " + what).
[[noreturn]] void bad_input(const std::string& what);

inline std::string str(std::size_t i) { return std::to_string(i); }

inline bool is_start(const Product& a, std::uint32_t p) { return a.system[p] == kStart; }

/// A goal that halts: the robot is never in Start, so a Start state never halts.
inline bool is_halting_goal(const Product& a, std::uint32_t p) {
  return a.halting[p] && !is_start(a, p);
}

/// An accepting state with a cycle through it (a non-trivial SCC) that does not halt.
inline bool is_cycle_goal(const Product& a, const Sccs& sccs, std::uint32_t p) {
  return a.accepting[p] && !a.halting[p] && !sccs.trivial[sccs.component[p]];
}

/// A's predecessors as a reversed copy of its graph, made only when a search first needs it.
class LazyPredecessors {
 public:
  explicit LazyPredecessors(const Product& a) : a_(a) {}
  const CsrGraph& get() {
    if (!reversed_) reversed_ = detail::reversed_unchecked(a_.graph);
    return *reversed_;
  }

 private:
  const Product& a_;
  std::optional<CsrGraph> reversed_;
};

}  // namespace tlmp::automata::search_detail
