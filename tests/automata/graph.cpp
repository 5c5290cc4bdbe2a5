// CSR graphs: Tarjan's components against a mutual-reachability oracle (transitive closure) on
// random graphs with self-loops and parallel edges, the reverse topological numbering, the
// `trivial` flags, reversed() and reachable_from() against the same oracle, hand-made graphs
// with known numbering, malformed graphs, and 2,000,000-vertex paths and cycles (no recursion).
#include "tlmp/automata/graph.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "support/property.hpp"

using tlmp::automata::CsrGraph;
using tlmp::automata::reachable_from;
using tlmp::automata::reversed;
using tlmp::automata::strongly_connected_components;
using tlmp::test::check_property;

namespace {

using EdgeList = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

/// A uniform draw from [lo, hi), at RapidCheck's nominal size (see tests/automata/emptiness.cpp).
template <class T>
T uniform(T lo, T hi) {
  return *rc::gen::resize(100, rc::gen::inRange<T>(lo, hi));
}

/// The CSR graph of n vertices with `edges`, each vertex's successors in list order.
CsrGraph csr(std::size_t n, const EdgeList& edges) {
  std::vector<std::vector<std::uint32_t>> out(n);
  for (const auto& [u, v] : edges) out[u].push_back(v);
  CsrGraph g;
  for (const auto& succ : out) {
    g.targets.insert(g.targets.end(), succ.begin(), succ.end());
    g.offsets.push_back(static_cast<std::uint32_t>(g.targets.size()));
  }
  return g;
}

struct RandomGraph {
  std::size_t n;
  EdgeList edges;
};

/// 0–30 vertices, sparse to dense (up to 4 edges per vertex), self-loops and parallel edges
/// included.
RandomGraph random_graph() {
  const auto n = uniform<std::size_t>(0, 31);
  RandomGraph g{n, {}};
  if (n == 0) return g;
  const auto m = uniform<std::size_t>(0, 4 * n + 1);
  for (std::size_t k = 0; k < m; ++k) {
    g.edges.emplace_back(uniform<std::uint32_t>(0, static_cast<std::uint32_t>(n)),
                         uniform<std::uint32_t>(0, static_cast<std::uint32_t>(n)));
  }
  return g;
}

/// reach[u][v]: v is reachable from u by zero or more edges (Warshall's closure).
std::vector<std::vector<bool>> closure(const RandomGraph& g) {
  std::vector<std::vector<bool>> reach(g.n, std::vector<bool>(g.n, false));
  for (std::size_t u = 0; u < g.n; ++u) reach[u][u] = true;
  for (const auto& [u, v] : g.edges) reach[u][v] = true;
  for (std::size_t k = 0; k < g.n; ++k) {
    for (std::size_t i = 0; i < g.n; ++i) {
      if (!reach[i][k]) continue;
      for (std::size_t j = 0; j < g.n; ++j) {
        if (reach[k][j]) reach[i][j] = true;
      }
    }
  }
  return reach;
}

std::multiset<std::pair<std::uint32_t, std::uint32_t>> edge_multiset(const CsrGraph& g) {
  std::multiset<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::uint32_t u = 0; u < g.num_vertices(); ++u) {
    for (std::uint32_t v : g.successors(u)) edges.emplace(u, v);
  }
  return edges;
}

}  // namespace

// ---- Tarjan against the oracle ----

TEST_CASE("strongly_connected_components agrees with mutual reachability on random graphs") {
  check_property("same component iff mutually reachable; numbering; trivial flags", 600, [] {
    const RandomGraph rg = random_graph();
    const CsrGraph g = csr(rg.n, rg.edges);
    const auto sccs = strongly_connected_components(g);
    const auto reach = closure(rg);
    RC_ASSERT(sccs.component.size() == rg.n);
    RC_ASSERT(sccs.trivial.size() == sccs.count);
    // The numbers used are exactly 0 … count-1.
    const std::set<std::uint32_t> used(sccs.component.begin(), sccs.component.end());
    RC_ASSERT(used.size() == sccs.count);
    if (sccs.count > 0) RC_ASSERT(*used.rbegin() + 1 == sccs.count);
    for (std::size_t u = 0; u < rg.n; ++u) {
      for (std::size_t v = 0; v < rg.n; ++v) {
        RC_ASSERT((sccs.component[u] == sccs.component[v]) == (reach[u][v] && reach[v][u]));
      }
    }
    // Reverse topological order: an edge never leads to a larger number.
    for (const auto& [u, v] : rg.edges) RC_ASSERT(sccs.component[v] <= sccs.component[u]);
    // Trivial: one vertex and no self-loop.
    std::map<std::uint32_t, std::size_t> size;
    for (std::uint32_t c : sccs.component) ++size[c];
    std::set<std::uint32_t> self_loop_components;
    for (const auto& [u, v] : rg.edges) {
      if (u == v) self_loop_components.insert(sccs.component[u]);
    }
    for (std::uint32_t c = 0; c < sccs.count; ++c) {
      const bool trivial = size[c] == 1 && !self_loop_components.contains(c);
      RC_ASSERT(static_cast<bool>(sccs.trivial[c]) == trivial);
    }
  });
}

TEST_CASE("strongly_connected_components numbers components as Tarjan emits them") {
  // 0 -> 1 <-> 2 -> 3, and 4 -> 0 (4 is explored last, from its own root); 3 has a self-loop.
  const CsrGraph g = csr(5, {{0, 1}, {1, 2}, {2, 1}, {2, 3}, {3, 3}, {4, 0}});
  const auto sccs = strongly_connected_components(g);
  CHECK(sccs.count == 4);
  CHECK(sccs.component == std::vector<std::uint32_t>{2, 1, 1, 0, 3});
  CHECK(sccs.trivial == std::vector<bool>{false, false, true, true});
}

TEST_CASE("strongly_connected_components of the empty graph") {
  const auto sccs = strongly_connected_components(CsrGraph{});
  CHECK(sccs.count == 0);
  CHECK(sccs.component.empty());
  CHECK(sccs.trivial.empty());
}

TEST_CASE("malformed CSR graphs are rejected with a message") {
  CsrGraph bad_target = csr(2, {{0, 1}});
  bad_target.targets[0] = 7;
  CHECK_THROWS_WITH(strongly_connected_components(bad_target),
                    Catch::Contains("targets vertex 7"));
  CsrGraph no_offsets;
  no_offsets.offsets.clear();
  CHECK_THROWS_AS(reversed(no_offsets), std::invalid_argument);
  CsrGraph short_offsets = csr(2, {{0, 1}, {1, 0}});
  short_offsets.offsets.back() = 1;
  CHECK_THROWS_WITH(reachable_from(short_offsets, std::vector<std::uint32_t>{0}),
                    Catch::Contains("offsets.back()"));
  const CsrGraph ok = csr(2, {{0, 1}});
  CHECK_THROWS_WITH(reachable_from(ok, std::vector<std::uint32_t>{2}),
                    Catch::Contains("source 2"));
}

// ---- reversed and reachable_from ----

TEST_CASE("reversed reverses every edge and round-trips") {
  check_property("edges reversed, sources sorted, reversed twice = same edge multiset", 500, [] {
    const RandomGraph rg = random_graph();
    const CsrGraph g = csr(rg.n, rg.edges);
    const CsrGraph r = reversed(g);
    RC_ASSERT(r.num_vertices() == rg.n);
    RC_ASSERT(r.num_edges() == rg.edges.size());
    std::multiset<std::pair<std::uint32_t, std::uint32_t>> flipped;
    for (const auto& [u, v] : rg.edges) flipped.emplace(v, u);
    RC_ASSERT(edge_multiset(r) == flipped);
    for (std::uint32_t v = 0; v < r.num_vertices(); ++v) {
      const auto succ = r.successors(v);
      RC_ASSERT(std::is_sorted(succ.begin(), succ.end()));
    }
    RC_ASSERT(edge_multiset(reversed(r)) == edge_multiset(g));
  });
}

TEST_CASE("reachable_from agrees with the transitive closure") {
  check_property("v reached iff some source reaches v", 500, [] {
    const RandomGraph rg = random_graph();
    const CsrGraph g = csr(rg.n, rg.edges);
    std::vector<std::uint32_t> sources;
    if (rg.n > 0) {
      const auto k = uniform<std::size_t>(0, 4);
      for (std::size_t i = 0; i < k; ++i) {
        sources.push_back(uniform<std::uint32_t>(0, static_cast<std::uint32_t>(rg.n)));
      }
    }
    const auto reach = closure(rg);
    const std::vector<bool> seen = reachable_from(g, sources);
    RC_ASSERT(seen.size() == rg.n);
    for (std::size_t v = 0; v < rg.n; ++v) {
      const bool expected = std::ranges::any_of(sources, [&](std::uint32_t s) { return reach[s][v]; });
      RC_ASSERT(static_cast<bool>(seen[v]) == expected);
    }
  });
}

// ---- two-million-vertex graphs: the search must not recurse ----

TEST_CASE("two-million-vertex paths and cycles") {
  constexpr std::uint32_t n = 2'000'000;
  CsrGraph path;
  path.offsets.reserve(n + 1);
  for (std::uint32_t v = 0; v < n; ++v) {
    if (v + 1 < n) path.targets.push_back(v + 1);
    path.offsets.push_back(static_cast<std::uint32_t>(path.targets.size()));
  }

  SECTION("a path has n trivial components, the last vertex emitted first") {
    const auto sccs = strongly_connected_components(path);
    REQUIRE(sccs.count == n);
    bool numbered = true;
    for (std::uint32_t v = 0; v < n; ++v) numbered = numbered && sccs.component[v] == n - 1 - v;
    CHECK(numbered);
    CHECK(std::ranges::count(sccs.trivial, true) == n);
    const std::vector<std::uint32_t> source{0};
    CHECK(std::ranges::count(reachable_from(path, source), true) == n);
    const std::vector<std::uint32_t> last{n - 1};
    CHECK(std::ranges::count(reachable_from(reversed(path), last), true) == n);
  }
  SECTION("closing the path into a cycle gives one non-trivial component") {
    CsrGraph cycle = path;
    cycle.targets.push_back(0);
    cycle.offsets.back() = static_cast<std::uint32_t>(cycle.targets.size());
    const auto sccs = strongly_connected_components(cycle);
    CHECK(sccs.count == 1);
    CHECK(sccs.trivial == std::vector<bool>{false});
    CHECK(std::ranges::all_of(sccs.component, [](std::uint32_t c) { return c == 0; }));
  }
  SECTION("a self-loop at the end makes only that vertex non-trivial") {
    CsrGraph looped = path;
    looped.targets.push_back(n - 1);
    looped.offsets.back() = static_cast<std::uint32_t>(looped.targets.size());
    const auto sccs = strongly_connected_components(looped);
    REQUIRE(sccs.count == n);
    CHECK_FALSE(sccs.trivial[0]);
    CHECK(std::ranges::count(sccs.trivial, true) == n - 1);
  }
}
