#pragma once
// Boost.Graph as an independent oracle for the hand-written graph algorithms of automata/:
// the library's own algorithms run on the views of tlmp/automata/bgl.hpp, unchanged.
#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/visitors.hpp>
#include <boost/property_map/property_map.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <vector>

#include "tlmp/automata/bgl.hpp"
#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"

namespace tlmp::test::bgl {

namespace au = tlmp::automata;
namespace ab = tlmp::automata::bgl;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// boost::strong_components on any view: the component of each vertex (by index).
template <class View>
std::vector<std::uint32_t> strong_components(const View& g) {
  std::vector<std::uint32_t> component(num_vertices(g));
  boost::strong_components(
      g, boost::make_iterator_property_map(component.begin(), get(boost::vertex_index, g)));
  return component;
}

/// Whether two labellings of 0 … n-1 are the same partition (a bijection between labels).
inline bool same_partition(const std::vector<std::uint32_t>& x, const std::vector<std::uint32_t>& y) {
  if (x.size() != y.size()) return false;
  std::map<std::uint32_t, std::uint32_t> x_to_y;
  std::map<std::uint32_t, std::uint32_t> y_to_x;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto [ix, fresh_x] = x_to_y.emplace(x[i], y[i]);
    const auto [iy, fresh_y] = y_to_x.emplace(y[i], x[i]);
    if (ix->second != y[i] || iy->second != x[i]) return false;
  }
  return true;
}

/// A vertex is on a cycle iff its SCC has two vertices or it has a self-loop.
inline std::vector<bool> trivial_components(const au::CsrGraph& g,
                                            const std::vector<std::uint32_t>& component) {
  std::map<std::uint32_t, int> size;
  for (const std::uint32_t c : component) ++size[c];
  std::vector<bool> trivial(component.size());
  for (std::uint32_t v = 0; v < component.size(); ++v) {
    bool loop = false;
    for (const std::uint32_t t : g.successors(v)) loop = loop || t == v;
    trivial[v] = size[component[v]] == 1 && !loop;
  }
  return trivial;
}

/// boost::breadth_first_search from several sources: hops from the nearest (+infinity where
/// none reaches).
template <class View, class Vertex>
std::vector<double> hops_from(const View& g, const std::vector<Vertex>& sources) {
  std::vector<double> hops(num_vertices(g), kInf);
  for (const Vertex s : sources) hops[ab::index_of(s)] = 0;
  auto distance = boost::make_iterator_property_map(hops.begin(), get(boost::vertex_index, g));
  std::vector<boost::default_color_type> color(num_vertices(g));
  boost::queue<Vertex> buffer;
  boost::breadth_first_search(
      g, sources.begin(), sources.end(), buffer,
      boost::make_bfs_visitor(boost::record_distances(distance, boost::on_tree_edge())),
      boost::make_iterator_property_map(color.begin(), get(boost::vertex_index, g)));
  return hops;
}

/// boost::dijkstra_shortest_paths from one source, on the view's edge_weight map.
template <class View, class Vertex>
std::vector<double> distances_from(const View& g, Vertex source) {
  std::vector<double> distance(num_vertices(g), kInf);
  boost::dijkstra_shortest_paths(
      g, source,
      boost::distance_map(
          boost::make_iterator_property_map(distance.begin(), get(boost::vertex_index, g))));
  return distance;
}

/// What the feedback policy should find, by brute force on BGL: the shortest cycle through
/// every cycle goal (a Dijkstra from it, closed by its cheapest in-edge), and every state's
/// optimal lasso cost (one Dijkstra on the reversed product from a super-source whose edge to
/// each goal costs the goal's own value).
struct PolicyOracle {
  std::vector<double> cycle;  ///< shortest cycle cost through each cycle goal, else +infinity
  std::vector<double> cost;   ///< optimal lasso cost from each state
};

inline PolicyOracle policy_oracle(const au::Product& a, const au::LetteredSystem& d,
                                  const au::Sccs& sccs, double beta) {
  const std::vector<double> weight = ab::product_edge_costs(a, d);
  const ab::ProductView forward(a, weight);
  const auto n = static_cast<std::uint32_t>(a.num_states());
  PolicyOracle o;
  o.cycle.assign(n, kInf);
  // The goals and their own values (product_search.hpp: halting states take the stutter loop).
  std::vector<double> own(n, kInf);
  for (std::uint32_t g = 0; g < n; ++g) {
    const bool start = a.system[g] == au::Product::kStart;
    if (start) continue;
    if (a.halting[g]) {
      own[g] = beta * (d.halt_cost.empty() ? 0.0 : d.halt_cost[a.system[g]]);
    } else if (a.accepting[g] && !sccs.trivial[sccs.component[g]]) {
      const std::vector<double> from_g = distances_from(forward, au::ProductStateId(g));
      for (std::uint32_t u = 0; u < n; ++u) {
        for (std::uint32_t e = a.graph.first_edge(u); e < a.graph.end_edge(u); ++e) {
          if (a.graph.targets[e] == g) o.cycle[g] = std::min(o.cycle[g], from_g[u] + weight[e]);
        }
      }
      own[g] = beta * o.cycle[g];
    }
  }
  // The reversed product plus a super-source n → g of weight own[g].
  au::CsrGraph reversed;
  std::vector<double> reversed_weight;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> in(n + 1);
  for (std::uint32_t u = 0; u < n; ++u) {
    for (std::uint32_t e = a.graph.first_edge(u); e < a.graph.end_edge(u); ++e) {
      in[a.graph.targets[e]].emplace_back(u, weight[e]);
    }
  }
  for (std::uint32_t g = 0; g < n; ++g) {
    if (own[g] != kInf) in[n].emplace_back(g, own[g]);
  }
  reversed.offsets = {0};
  for (const auto& edges : in) {
    for (const auto& [v, w] : edges) {
      reversed.targets.push_back(v);
      reversed_weight.push_back(w);
    }
    reversed.offsets.push_back(static_cast<std::uint32_t>(reversed.targets.size()));
  }
  const ab::CsrView<std::uint32_t> backward(reversed, reversed_weight);
  o.cost = distances_from(backward, n);
  o.cost.pop_back();
  return o;
}

/// Relative-or-absolute closeness for sums of real costs taken in different orders.
inline bool near(double x, double y) {
  if (x == y) return true;
  return std::abs(x - y) <= 1e-9 * std::max({1.0, std::abs(x), std::abs(y)});
}

}  // namespace tlmp::test::bgl
