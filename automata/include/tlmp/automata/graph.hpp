#pragma once
/// \file
/// Directed graphs in compressed sparse row form and their strongly connected components
/// (Tarjan, iterative), shared by Büchi emptiness and the product automaton of Sec. V.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace tlmp::automata {

/// Vertices 0 … n-1; the successors of v are targets[offsets[v] … offsets[v+1]).
/// Invariant: offsets.size() == n + 1, offsets.front() == 0, offsets.back() == targets.size().
struct CsrGraph {
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> targets;

  std::size_t num_vertices() const { return offsets.size() - 1; }
  std::size_t num_edges() const { return targets.size(); }
  std::span<const std::uint32_t> successors(std::uint32_t v) const {
    return {targets.data() + offsets[v], targets.data() + offsets[v + 1]};
  }
  /// Index range of v's edges in `targets` (for data stored per edge).
  std::uint32_t first_edge(std::uint32_t v) const { return offsets[v]; }
  std::uint32_t end_edge(std::uint32_t v) const { return offsets[v + 1]; }
};

/// The graph with every edge reversed (successors sorted by source, so deterministic).
CsrGraph reversed(const CsrGraph& g);

/// Strongly connected components: component[v] for every vertex, components numbered in
/// reverse topological order (a component's successors have smaller numbers), as Tarjan emits
/// them; `trivial[c]` is true when component c is one vertex without a self-loop (no cycle).
struct Sccs {
  std::vector<std::uint32_t> component;
  std::uint32_t count = 0;
  std::vector<bool> trivial;
};

/// Tarjan's algorithm (1972) with an explicit stack: no recursion-depth limit on graphs with
/// millions of vertices. Every vertex is assigned, reachable or not.
Sccs strongly_connected_components(const CsrGraph& g);

/// The vertices reachable from `sources` (breadth-first), as a mask.
std::vector<bool> reachable_from(const CsrGraph& g, std::span<const std::uint32_t> sources);

}  // namespace tlmp::automata
