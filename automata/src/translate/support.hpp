#pragma once
/// \file
/// Private to the LTL → Büchi translator (automata/src/translate/): guards under the exclusive-group
/// assumption, fixed-width bit sets of alternating-automaton states, strongly connected
/// components of index graphs and the size limits every stage checks.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/translate.hpp"

namespace tlmp::automata::translate_detail {

/// Every stage also stops beyond this many edges per allowed state (a GBA state of and-F n = 20
/// alone has 2^20 transitions): the edge count, not the state count, is what exhausts memory.
inline constexpr std::size_t kEdgesPerState = 16;

/// Throws TranslationLimit when `count` exceeds `limit` (options.max_states, or the edge budget
/// derived from it), naming the stage, what is counted and the option's value.
void check_limit(std::string_view stage, std::string_view what, std::size_t count,
                 std::size_t limit, const TranslateOptions& options);

/// The edge budget of a stage for the options' state limit.
std::size_t edge_limit(const TranslateOptions& options);

/// Conjunction and implication of cubes, under the assumption that at most one proposition of
/// each exclusive group holds (TranslateOptions::exclusive, the paper's disjoint regions).
/// Cubes are kept normalised: a cube with a positive literal of a group carries no negative
/// literal of that group (they are implied), and no cube has two positive literals of a group.
class Guards {
 public:
  Guards() = default;
  /// `groups[k]` is the bit mask of the k-th group over the proposition table.
  explicit Guards(const std::vector<std::uint64_t>& groups);

  /// The conjunction, normalised, or false (returned as `satisfiable() == false`).
  Cube conj(Cube a, Cube b) const {
    Cube c = a & b;
    if (!c.satisfiable()) return c;
    if (grouped_ == 0) return c;
    return normalise(c);
  }
  /// Every letter respecting the groups that satisfies `a` satisfies `b`.
  bool implies(Cube a, Cube b) const {
    if ((b.pos & ~a.pos) != 0) return false;
    if ((b.neg & ~a.neg) == 0) return true;
    return grouped_ != 0 && (b.neg & ~(a.neg | implied_negatives(a.pos))) == 0;
  }
  /// A cube of one literal (normalised trivially).
  static Cube literal(std::size_t index, bool positive) {
    const std::uint64_t bit = std::uint64_t{1} << index;
    return positive ? Cube{bit, 0} : Cube{0, bit};
  }
  /// The propositions in `vars` and the other members of their groups.
  std::uint64_t related(std::uint64_t vars) const {
    std::uint64_t out = vars;
    for (std::uint64_t p = vars & grouped_; p != 0; p &= p - 1) {
      out |= others_[static_cast<std::size_t>(std::countr_zero(p))];
    }
    return out;
  }

 private:
  Cube normalise(Cube c) const;
  std::uint64_t implied_negatives(std::uint64_t pos) const {
    std::uint64_t neg = 0;
    for (std::uint64_t p = pos & grouped_; p != 0; p &= p - 1) {
      neg |= others_[static_cast<std::size_t>(std::countr_zero(p))];
    }
    return neg;
  }

  std::uint64_t grouped_ = 0;
  /// others_[i]: the other members of i's group (0 for ungrouped propositions).
  std::vector<std::uint64_t> others_ = std::vector<std::uint64_t>(kMaxPropositions, 0);
};

/// Strongly connected components of a graph given by out-edge lists (`target(edge)` is the
/// vertex an edge leads to), by an iterative Tarjan: component[v] for every vertex, numbered in
/// reverse topological order (successors first).
struct Components {
  std::vector<std::uint32_t> component;
  std::uint32_t count = 0;
};

template <class Edge, class Target>
Components strongly_connected(const std::vector<std::vector<Edge>>& out, Target target) {
  constexpr std::uint32_t kUnvisited = ~std::uint32_t{0};
  const std::size_t n = out.size();
  Components result;
  result.component.assign(n, kUnvisited);
  std::vector<std::uint32_t> index(n, kUnvisited);
  std::vector<std::uint32_t> low(n, 0);
  std::vector<std::uint32_t> stack;
  std::vector<bool> on_stack(n, false);
  // The DFS call stack, explicit: (vertex, position in its edge list).
  std::vector<std::pair<std::uint32_t, std::size_t>> frames;
  std::uint32_t next_index = 0;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (index[root] != kUnvisited) continue;
    frames.emplace_back(root, 0);
    index[root] = low[root] = next_index++;
    stack.push_back(root);
    on_stack[root] = true;
    while (!frames.empty()) {
      auto& [v, pos] = frames.back();
      if (pos < out[v].size()) {
        const std::uint32_t w = target(out[v][pos++]);
        if (index[w] == kUnvisited) {
          index[w] = low[w] = next_index++;
          stack.push_back(w);
          on_stack[w] = true;
          frames.emplace_back(w, 0);
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const std::uint32_t done = v;
      frames.pop_back();
      if (!frames.empty()) {
        const std::uint32_t parent = frames.back().first;
        low[parent] = std::min(low[parent], low[done]);
      }
      if (low[done] == index[done]) {
        std::uint32_t w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = false;
          result.component[w] = result.count;
        } while (w != done);
        ++result.count;
      }
    }
  }
  return result;
}

/// The vertices reachable from `initial` in a graph given by out-edge lists (`edge.to` is the
/// target), by an iterative depth-first search: the first step of every SCC-based pruning.
template <class Edge>
std::vector<bool> reachable_from(const std::vector<std::vector<Edge>>& out,
                                 const std::vector<std::uint32_t>& initial) {
  std::vector<bool> reachable(out.size(), false);
  std::vector<std::uint32_t> stack(initial.begin(), initial.end());
  for (std::uint32_t s : stack) reachable[s] = true;
  while (!stack.empty()) {
    const std::uint32_t s = stack.back();
    stack.pop_back();
    for (const Edge& e : out[s]) {
      if (!reachable[e.to]) {
        reachable[e.to] = true;
        stack.push_back(e.to);
      }
    }
  }
  return reachable;
}

/// Keeps the states in `keep`, renumbered in order, in place: edges to dropped states go,
/// initial states are renumbered. Returns the new id of each kept state (for data kept per
/// state beside the graph) and leaves `out` with the kept states only.
template <class Edge>
std::vector<std::uint32_t> restrict_states(std::vector<std::vector<Edge>>& out,
                                           std::vector<std::uint32_t>& initial,
                                           const std::vector<bool>& keep) {
  std::vector<std::uint32_t> id(out.size(), 0);
  std::uint32_t n = 0;
  for (std::size_t s = 0; s < out.size(); ++s) {
    if (keep[s]) id[s] = n++;
  }
  for (std::size_t s = 0; s < out.size(); ++s) {
    if (!keep[s]) continue;
    auto& edges = out[s];
    std::erase_if(edges, [&](const Edge& e) { return !keep[e.to]; });
    for (Edge& e : edges) e.to = id[e.to];
    if (id[s] != s) out[id[s]] = std::move(edges);
  }
  out.resize(n);
  std::vector<std::uint32_t> kept_initial;
  for (std::uint32_t s : initial) {
    if (keep[s]) kept_initial.push_back(id[s]);
  }
  initial = std::move(kept_initial);
  return id;
}

/// Successor lists as plain vertex numbers.
inline Components strongly_connected(const std::vector<std::vector<std::uint32_t>>& successors) {
  return strongly_connected(successors, [](std::uint32_t w) { return w; });
}

/// Signatures of the states of a partition-refinement round, stored flat: state s's signature
/// is the words added between begin(s) and the next begin. `classify` numbers the distinct
/// signatures in order of first occurrence.
class Signatures {
 public:
  void clear() {
    words_.clear();
    starts_.clear();
  }
  void reserve(std::size_t states, std::size_t words) {
    starts_.reserve(states);
    words_.reserve(words);
  }
  void begin() { starts_.push_back(words_.size()); }
  void add(std::uint64_t w) { words_.push_back(w); }
  /// ids[s] = the class of state s; returns the number of classes.
  std::size_t classify(std::vector<std::uint32_t>& ids) const;

 private:
  std::vector<std::uint64_t> words_;
  std::vector<std::size_t> starts_;
};

/// Words of a bit set over `n` elements.
inline std::size_t words_for(std::size_t n) { return n == 0 ? 1 : (n + 63) / 64; }

}  // namespace tlmp::automata::translate_detail
