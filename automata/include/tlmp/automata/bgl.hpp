#pragma once
/// \file
/// Boost.Graph views of tlmp's graphs (opt-in): the system D' as the product sees it
/// (LetteredSystem), a Büchi automaton (Buchi, Def. 3) and the product A = D' × B (Product,
/// Def. 5) model BGL's VertexListGraph and IncidenceGraph, with a vertex_index map, an
/// edge_weight map and label maps, so that boost::strong_components,
/// boost::breadth_first_search and boost::dijkstra_shortest_paths run on them unchanged:
///
///     const tlmp::automata::bgl::ProductView g(product);
///     std::vector<std::uint32_t> component(num_vertices(g));
///     boost::strong_components(g, boost::make_iterator_property_map(
///                                     component.begin(), get(boost::vertex_index, g)));
///
/// This is the only public header of tlmp that includes Boost: include it and link
/// Boost::headers (`find_package(Boost)`), or link the CMake target tlmp::automata_bgl, which
/// adds Boost::headers to tlmp::automata. Nothing else in tlmp needs Boost to be included.
///
/// The views borrow what they view (it must outlive them) and copy nothing; a vertex is the
/// graph's own state type (ProductStateId for A, StateId for B, the state index for D'), an
/// edge a small value naming its source, target and position.
///
/// The FTS. abstraction/'s triangle FTS (Def. 2) has no view of its own: abstraction does not
/// depend on automata or Boost, and the FTS as the product searches it is a LetteredSystem —
/// planning::planning_system(t, b, x0, cost) (with the start state, edge and halt costs of the
/// planner), or lettered_system(fts, b) for the bare FTS — so SystemView covers it, and any
/// other labelled transition system, with the costs the product search uses.
///
/// The stutter loops of the product (Product::halting, Def. 6) are not edges of Product::graph
/// and so not edges of ProductView.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include <boost/graph/graph_traits.hpp>
#include <boost/graph/properties.hpp>
#include <boost/iterator/iterator_facade.hpp>
#include <boost/property_map/function_property_map.hpp>
#include <boost/property_map/property_map.hpp>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"

namespace tlmp::automata::bgl {

/// A vertex id's index (BGL's vertex_index) for the id types of tlmp: a strong id's index(),
/// or a plain integer itself.
template <class V>
std::size_t index_of(V v) {
  if constexpr (std::is_integral_v<V>) {
    return static_cast<std::size_t>(v);
  } else {
    return v.index();
  }
}

/// The id with index i (the inverse of index_of).
template <class V>
V id_of(std::size_t i) {
  if constexpr (std::is_integral_v<V>) {
    return static_cast<V>(i);
  } else {
    return V(static_cast<typename V::rep_type>(i));
  }
}

/// The functor behind the vertex_index maps of the views.
template <class V>
struct IndexOf {
  /// index_of(v).
  std::size_t operator()(V v) const { return index_of(v); }
};

/// The vertex_index map of a view over vertices of type V.
template <class V>
using VertexIndexMap = boost::function_property_map<IndexOf<V>, V, std::size_t>;

/// An edge of a view: source and target, and its position — the index of the edge in
/// CsrGraph::targets for D' and A (so that per-edge arrays such as LetteredSystem::edge_cost
/// index by it), its index in Buchi::out(source) for B.
template <class V>
struct EdgeRef {
  V source{};
  V target{};
  std::uint32_t index = 0;
  /// Edges are equal when they are the same edge (same source and position).
  friend bool operator==(const EdgeRef& x, const EdgeRef& y) {
    return x.source == y.source && x.index == y.index;
  }
};

/// The vertices 0 … n-1 as ids of type V (a random-access range, by value).
template <class V>
class VertexIterator
    : public boost::iterator_facade<VertexIterator<V>, V, std::random_access_iterator_tag, V> {
 public:
  VertexIterator() = default;
  /// The iterator at vertex index i.
  explicit VertexIterator(std::size_t i) : i_(i) {}

 private:
  friend class boost::iterator_core_access;
  V dereference() const { return id_of<V>(i_); }
  bool equal(const VertexIterator& o) const { return i_ == o.i_; }
  void increment() { ++i_; }
  void decrement() { --i_; }
  void advance(std::ptrdiff_t n) { i_ = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i_) + n); }
  std::ptrdiff_t distance_to(const VertexIterator& o) const {
    return static_cast<std::ptrdiff_t>(o.i_) - static_cast<std::ptrdiff_t>(i_);
  }
  std::size_t i_ = 0;
};

/// The out-edges of one vertex of a CsrGraph, as EdgeRef<V>.
template <class V>
class CsrOutEdgeIterator
    : public boost::iterator_facade<CsrOutEdgeIterator<V>, EdgeRef<V>,
                                    std::random_access_iterator_tag, EdgeRef<V>> {
 public:
  CsrOutEdgeIterator() = default;
  /// The iterator at edge e of g, whose source is `source`.
  CsrOutEdgeIterator(const CsrGraph* g, V source, std::uint32_t e) : g_(g), source_(source), e_(e) {}

 private:
  friend class boost::iterator_core_access;
  EdgeRef<V> dereference() const { return {source_, id_of<V>(g_->targets[e_]), e_}; }
  bool equal(const CsrOutEdgeIterator& o) const { return e_ == o.e_; }
  void increment() { ++e_; }
  void decrement() { --e_; }
  void advance(std::ptrdiff_t n) { e_ = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(e_) + n); }
  std::ptrdiff_t distance_to(const CsrOutEdgeIterator& o) const {
    return static_cast<std::ptrdiff_t>(o.e_) - static_cast<std::ptrdiff_t>(e_);
  }
  const CsrGraph* g_ = nullptr;
  V source_{};
  std::uint32_t e_ = 0;
};

/// What BGL's VertexListGraph and IncidenceGraph ask of a graph type.
struct Traversal : boost::vertex_list_graph_tag, boost::incidence_graph_tag {};

/// The common part of the views over a CsrGraph (D' and A): vertices 0 … n-1 as ids of type
/// V, out-edges in CSR order, and an edge weight per CSR edge (1 when no costs are given).
template <class V>
class CsrView {
 public:
  using vertex_descriptor = V;
  using edge_descriptor = EdgeRef<V>;
  using directed_category = boost::directed_tag;
  using edge_parallel_category = boost::allow_parallel_edge_tag;
  using traversal_category = Traversal;
  using vertex_iterator = VertexIterator<V>;
  using out_edge_iterator = CsrOutEdgeIterator<V>;
  using vertices_size_type = std::size_t;
  using edges_size_type = std::size_t;
  using degree_size_type = std::size_t;

  /// A view of g; `edge_costs`, when not empty, holds the weight of each edge of g (parallel
  /// to g.targets).
  explicit CsrView(const CsrGraph& g, std::span<const double> edge_costs = {})
      : graph_(&g), costs_(edge_costs) {}

  /// An id that is no vertex (BGL's null_vertex).
  static V null_vertex() { return id_of<V>(std::numeric_limits<std::uint32_t>::max()); }

  /// The viewed graph.
  const CsrGraph& graph() const { return *graph_; }
  /// The weight of edge e: its entry in the edge costs, or 1.
  double weight(const EdgeRef<V>& e) const { return costs_.empty() ? 1.0 : costs_[e.index]; }

 private:
  const CsrGraph* graph_;
  std::span<const double> costs_;
};

/// The functor behind the edge_weight maps of the CSR views.
template <class V>
struct WeightOf {
  const CsrView<V>* view = nullptr;
  /// The view's weight of e.
  double operator()(const EdgeRef<V>& e) const { return view->weight(e); }
};

/// The edge_weight map of a CSR view.
template <class V>
using EdgeWeightMap = boost::function_property_map<WeightOf<V>, EdgeRef<V>, double>;

/// BGL: the vertices of g.
template <class V>
std::pair<VertexIterator<V>, VertexIterator<V>> vertices(const CsrView<V>& g) {
  return {VertexIterator<V>(0), VertexIterator<V>(g.graph().num_vertices())};
}
/// BGL: the number of vertices of g.
template <class V>
std::size_t num_vertices(const CsrView<V>& g) {
  return g.graph().num_vertices();
}
/// BGL: the out-edges of v.
template <class V>
std::pair<CsrOutEdgeIterator<V>, CsrOutEdgeIterator<V>> out_edges(V v, const CsrView<V>& g) {
  const auto i = static_cast<std::uint32_t>(index_of(v));
  return {CsrOutEdgeIterator<V>(&g.graph(), v, g.graph().first_edge(i)),
          CsrOutEdgeIterator<V>(&g.graph(), v, g.graph().end_edge(i))};
}
/// BGL: the number of out-edges of v.
template <class V>
std::size_t out_degree(V v, const CsrView<V>& g) {
  const auto i = static_cast<std::uint32_t>(index_of(v));
  return g.graph().end_edge(i) - g.graph().first_edge(i);
}
/// BGL: the source of e.
template <class V>
V source(const EdgeRef<V>& e, const CsrView<V>&) {
  return e.source;
}
/// BGL: the target of e.
template <class V>
V target(const EdgeRef<V>& e, const CsrView<V>&) {
  return e.target;
}
/// BGL: the vertex_index map (a vertex's index in 0 … n-1).
template <class V>
VertexIndexMap<V> get(boost::vertex_index_t, const CsrView<V>&) {
  return VertexIndexMap<V>(IndexOf<V>{});
}
/// BGL: the edge_weight map (CsrView::weight). It refers to g, which must outlive it.
template <class V>
EdgeWeightMap<V> get(boost::edge_weight_t, const CsrView<V>& g) {
  return EdgeWeightMap<V>(WeightOf<V>{&g});
}

/// D' as the product sees it (LetteredSystem): vertices are D's states (plain indices; the
/// implicit Start state of D' is not a vertex), edges D's edges weighted by
/// LetteredSystem::edge_cost (1 each when it is empty: the hops model).
class SystemView : public CsrView<std::uint32_t> {
 public:
  /// A view of d (borrowed).
  explicit SystemView(const LetteredSystem& d) : CsrView(d.graph, d.edge_cost), system_(&d) {}
  /// The viewed system.
  const LetteredSystem& system() const { return *system_; }

 private:
  const LetteredSystem* system_;
};

/// The label map of a SystemView: the letter (valuation over B's propositions) state q is
/// observed as, h(q) of Def. 2.
inline auto label_map(const SystemView& g) {
  const LetteredSystem* d = &g.system();
  return boost::make_function_property_map<std::uint32_t, Valuation>(
      [d](std::uint32_t q) { return d->letters[d->letter[q]]; });
}

/// The product A (Product::graph): vertices are ProductStateIds, edges A's transitions. The
/// edge weights are `edge_costs` when given (product_edge_costs gives the product search's),
/// else 1 per edge (the hops model, where the Start edges cost 1 too, unlike in the search).
class ProductView : public CsrView<ProductStateId> {
 public:
  /// A view of a (borrowed); `edge_costs`, when not empty, parallel to a.graph.targets.
  explicit ProductView(const Product& a, std::span<const double> edge_costs = {})
      : CsrView(a.graph, edge_costs), product_(&a) {}
  /// The viewed product.
  const Product& product() const { return *product_; }

 private:
  const Product* product_;
};

/// The accepting map of a ProductView: p ∈ F_A = Q' × F (Def. 5).
inline auto accepting_map(const ProductView& g) {
  const Product* a = &g.product();
  return boost::make_function_property_map<ProductStateId, bool>(
      [a](ProductStateId p) { return static_cast<bool>(a->accepting[p.index()]); });
}

/// The label map of a ProductView: the pair (D' state, Büchi state) of each product state
/// (Product::kStart for the Start states).
inline auto label_map(const ProductView& g) {
  const Product* a = &g.product();
  return boost::make_function_property_map<ProductStateId, std::pair<std::uint32_t, StateId>>(
      [a](ProductStateId p) {
        return std::pair{a->system[p.index()], StateId(a->buchi[p.index()])};
      });
}

/// The cost the product search prices each edge of a.graph at (product_search.hpp's
/// objective): D's edge cost of system[p] → system[p'] (the cheapest parallel edge; 1 each when
/// d has no edge costs), and for an edge out of a Start state the initial cost of its target
/// (0 when d has none). Parallel to a.graph.targets, for ProductView's edge weights. `a` must be
/// built from `d`.
inline std::vector<double> product_edge_costs(const Product& a, const LetteredSystem& d) {
  std::vector<double> initial_cost(d.graph.num_vertices(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < d.initial.size(); ++i) {
    const double c = d.initial_cost.empty() ? 0 : d.initial_cost[i];
    initial_cost[d.initial[i]] = std::min(initial_cost[d.initial[i]], c);
  }
  std::vector<double> costs(a.graph.num_edges());
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    for (std::uint32_t e = a.graph.first_edge(p); e < a.graph.end_edge(p); ++e) {
      const std::uint32_t q2 = a.system[a.graph.targets[e]];
      if (a.system[p] == Product::kStart) {
        costs[e] = initial_cost[q2];
        continue;
      }
      double best = std::numeric_limits<double>::infinity();
      const std::uint32_t q = a.system[p];
      for (std::uint32_t f = d.graph.first_edge(q); f < d.graph.end_edge(q); ++f) {
        if (d.graph.targets[f] == q2) best = std::min(best, d.edge_cost.empty() ? 1.0 : d.edge_cost[f]);
      }
      costs[e] = best;
    }
  }
  return costs;
}

/// The out-edges of one state of a Büchi automaton, as EdgeRef<StateId> (index: position in
/// Buchi::out(source)).
class BuchiOutEdgeIterator
    : public boost::iterator_facade<BuchiOutEdgeIterator, EdgeRef<StateId>,
                                    std::random_access_iterator_tag, EdgeRef<StateId>> {
 public:
  BuchiOutEdgeIterator() = default;
  /// The iterator at position i of out(source).
  BuchiOutEdgeIterator(std::span<const Edge> out, StateId source, std::uint32_t i)
      : out_(out), source_(source), i_(i) {}

 private:
  friend class boost::iterator_core_access;
  EdgeRef<StateId> dereference() const { return {source_, out_[i_].to, i_}; }
  bool equal(const BuchiOutEdgeIterator& o) const { return i_ == o.i_; }
  void increment() { ++i_; }
  void decrement() { --i_; }
  void advance(std::ptrdiff_t n) { i_ = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(i_) + n); }
  std::ptrdiff_t distance_to(const BuchiOutEdgeIterator& o) const {
    return static_cast<std::ptrdiff_t>(o.i_) - static_cast<std::ptrdiff_t>(i_);
  }
  std::span<const Edge> out_;
  StateId source_{};
  std::uint32_t i_ = 0;
};

/// A Büchi automaton B (Def. 3): vertices are its StateIds, edges its guarded edges (one per
/// guard: parallel edges with different guards stay apart).
class BuchiView {
 public:
  using vertex_descriptor = StateId;
  using edge_descriptor = EdgeRef<StateId>;
  using directed_category = boost::directed_tag;
  using edge_parallel_category = boost::allow_parallel_edge_tag;
  using traversal_category = Traversal;
  using vertex_iterator = VertexIterator<StateId>;
  using out_edge_iterator = BuchiOutEdgeIterator;
  using vertices_size_type = std::size_t;
  using edges_size_type = std::size_t;
  using degree_size_type = std::size_t;

  /// A view of b (borrowed).
  explicit BuchiView(const Buchi& b) : buchi_(&b) {}
  /// An id that is no state (BGL's null_vertex).
  static StateId null_vertex() { return StateId(std::numeric_limits<std::uint32_t>::max()); }
  /// The viewed automaton.
  const Buchi& buchi() const { return *buchi_; }

 private:
  const Buchi* buchi_;
};

/// BGL: the states of g.
inline std::pair<VertexIterator<StateId>, VertexIterator<StateId>> vertices(const BuchiView& g) {
  return {VertexIterator<StateId>(0), VertexIterator<StateId>(g.buchi().num_states())};
}
/// BGL: the number of states of g.
inline std::size_t num_vertices(const BuchiView& g) { return g.buchi().num_states(); }
/// BGL: the edges out of s.
inline std::pair<BuchiOutEdgeIterator, BuchiOutEdgeIterator> out_edges(StateId s, const BuchiView& g) {
  const std::span<const Edge> out = g.buchi().out(s);
  return {BuchiOutEdgeIterator(out, s, 0),
          BuchiOutEdgeIterator(out, s, static_cast<std::uint32_t>(out.size()))};
}
/// BGL: the number of edges out of s.
inline std::size_t out_degree(StateId s, const BuchiView& g) { return g.buchi().out(s).size(); }
/// BGL: the source of e.
inline StateId source(const EdgeRef<StateId>& e, const BuchiView&) { return e.source; }
/// BGL: the target of e.
inline StateId target(const EdgeRef<StateId>& e, const BuchiView&) { return e.target; }
/// BGL: the vertex_index map (StateId::index()).
inline VertexIndexMap<StateId> get(boost::vertex_index_t, const BuchiView&) {
  return VertexIndexMap<StateId>(IndexOf<StateId>{});
}

/// The guard map of a BuchiView: the cube each edge reads (its label).
inline auto guard_map(const BuchiView& g) {
  const Buchi* b = &g.buchi();
  return boost::make_function_property_map<EdgeRef<StateId>, Cube>(
      [b](const EdgeRef<StateId>& e) { return b->out(e.source)[e.index].guard; });
}

/// The accepting map of a BuchiView: s ∈ F.
inline auto accepting_map(const BuchiView& g) {
  const Buchi* b = &g.buchi();
  return boost::make_function_property_map<StateId, bool>(
      [b](StateId s) { return b->is_accepting(s); });
}

}  // namespace tlmp::automata::bgl

/// BGL's property_map lookups for the views' built-in properties.
namespace boost {
/// vertex_index of a CSR view.
template <class V>
struct property_map<tlmp::automata::bgl::CsrView<V>, vertex_index_t> {
  using type = tlmp::automata::bgl::VertexIndexMap<V>;
  using const_type = type;
};
/// vertex_index of D'.
template <>
struct property_map<tlmp::automata::bgl::SystemView, vertex_index_t>
    : property_map<tlmp::automata::bgl::CsrView<std::uint32_t>, vertex_index_t> {};
/// vertex_index of A.
template <>
struct property_map<tlmp::automata::bgl::ProductView, vertex_index_t>
    : property_map<tlmp::automata::bgl::CsrView<tlmp::automata::ProductStateId>, vertex_index_t> {};
/// vertex_index of B.
template <>
struct property_map<tlmp::automata::bgl::BuchiView, vertex_index_t> {
  using type = tlmp::automata::bgl::VertexIndexMap<tlmp::automata::StateId>;
  using const_type = type;
};
/// edge_weight of a CSR view.
template <class V>
struct property_map<tlmp::automata::bgl::CsrView<V>, edge_weight_t> {
  using type = tlmp::automata::bgl::EdgeWeightMap<V>;
  using const_type = type;
};
/// edge_weight of D'.
template <>
struct property_map<tlmp::automata::bgl::SystemView, edge_weight_t>
    : property_map<tlmp::automata::bgl::CsrView<std::uint32_t>, edge_weight_t> {};
/// edge_weight of A.
template <>
struct property_map<tlmp::automata::bgl::ProductView, edge_weight_t>
    : property_map<tlmp::automata::bgl::CsrView<tlmp::automata::ProductStateId>, edge_weight_t> {};
}  // namespace boost
