// The hand-written graph algorithms of automata/ against Boost.Graph's, run unchanged on the
// views of tlmp/automata/bgl.hpp: Tarjan's SCCs (graph.hpp) against boost::strong_components,
// reachability and the hops passes against boost::breadth_first_search, the Dijkstra passes and
// the A* cycle searches of the feedback policy against boost::dijkstra_shortest_paths.
#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "support/bgl_oracle.hpp"
#include "support/property.hpp"
#include "tlmp/automata/bgl.hpp"
#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"

using tlmp::test::check_property;
namespace au = tlmp::automata;
namespace ab = tlmp::automata::bgl;
namespace ob = tlmp::test::bgl;

namespace {

template <class T>
T uniform(T lo, T hi) {
  return *rc::gen::resize(100, rc::gen::inRange<T>(lo, hi));
}

/// A random directed graph of 1 … max_vertices - 1 vertices and up to `max_degree` edges each
/// (self-loops and parallel edges included).
au::CsrGraph random_graph(std::uint32_t max_vertices, int max_degree) {
  const auto n = uniform<std::uint32_t>(1, max_vertices);
  au::CsrGraph g;
  for (std::uint32_t v = 0; v < n; ++v) {
    const int degree = uniform(0, max_degree + 1);
    for (int k = 0; k < degree; ++k) g.targets.push_back(uniform<std::uint32_t>(0, n));
    g.offsets.push_back(static_cast<std::uint32_t>(g.targets.size()));
  }
  return g;
}

/// A labelled transition system for lettered_system (as in product_search.cpp's tests).
struct Lts {
  std::vector<std::vector<std::uint32_t>> out;
  std::vector<std::vector<std::string>> labels;
  std::vector<std::uint32_t> initial;

  std::size_t num_states() const { return out.size(); }
  const std::vector<std::uint32_t>& initial_states() const { return initial; }
  const std::vector<std::uint32_t>& successors(std::uint32_t q) const { return out[q]; }
  const std::vector<std::string>& label(std::uint32_t q) const { return labels[q]; }
};

Lts random_lts(std::uint32_t max_states) {
  Lts d;
  const auto n = uniform<std::uint32_t>(1, max_states);
  d.out.resize(n);
  d.labels.resize(n);
  for (std::uint32_t q = 0; q < n; ++q) {
    const int degree = uniform(1, 4);
    for (int k = 0; k < degree; ++k) d.out[q].push_back(uniform<std::uint32_t>(0, n));
    for (const char* name : {"a", "b"}) {
      if (uniform(0, 2) == 0) d.labels[q].emplace_back(name);
    }
  }
  d.initial = {uniform<std::uint32_t>(0, n)};
  return d;
}

tlmp::logic::Formula random_formula() {
  // Recurrences (cycle goals) half of the time, random formulas (mostly halting goals) else.
  static const std::vector<std::string> recurrences = {
      "G F a & G F b", "G F (a & !b) & G F b", "G (a -> F b) & G F a", "G F a & F G !b",
      "F a & F b", "F (a & F b)"};
  if (uniform(0, 2) == 0) {
    return tlmp::logic::parse_formula_or_throw(recurrences[uniform<std::size_t>(0, recurrences.size())]);
  }
  std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
  const std::vector<std::string> props = {"a", "b"};
  const auto f = tlmp::logic::random_formula(rng, props, uniform<std::size_t>(1, 12),
                                             tlmp::logic::OperatorWeights::ltl_without_next());
  RC_LOG() << tlmp::logic::to_string(f) << "\n";
  return f;
}

enum class Costs { Unit, Integral, Real };

/// A random product: a random LTS × the translated automaton of a random formula, with unit,
/// small integral or real edge, halt and initial costs.
struct RandomProduct {
  au::Buchi b;
  au::LetteredSystem d;
  au::Product a;
  Costs costs = Costs::Unit;
};

RandomProduct random_product() {
  RandomProduct x;
  const Lts lts = random_lts(25);
  x.b = au::translate(random_formula());
  x.d = au::lettered_system(lts, x.b);
  x.costs = static_cast<Costs>(uniform(0, 3));
  const auto cost = [&] {
    return x.costs == Costs::Integral ? static_cast<double>(uniform(0, 6))
                                      : tlmp::test::uniform(0.0, 4.0);
  };
  if (x.costs != Costs::Unit) {
    for (std::size_t e = 0; e < x.d.graph.num_edges(); ++e) x.d.edge_cost.push_back(cost());
    for (std::size_t q = 0; q < x.d.graph.num_vertices(); ++q) x.d.halt_cost.push_back(cost());
    for (std::size_t i = 0; i < x.d.initial.size(); ++i) x.d.initial_cost.push_back(cost());
  }
  x.a = au::build_product(x.d, x.b);
  return x;
}

}  // namespace

TEST_CASE("Tarjan's SCCs are boost::strong_components' partition", "[bgl]") {
  check_property("random graphs", 300, [] {
    const au::CsrGraph g = random_graph(60, 3);
    const au::Sccs sccs = au::strongly_connected_components(g);
    const std::vector<std::uint32_t> component = ob::strong_components(ab::CsrView<std::uint32_t>(g));
    RC_ASSERT(ob::same_partition(sccs.component, component));
    const std::vector<bool> trivial = ob::trivial_components(g, component);
    for (std::uint32_t v = 0; v < g.num_vertices(); ++v) {
      RC_ASSERT(sccs.trivial[sccs.component[v]] == trivial[v]);
    }
  });
  check_property("random products and their automata", 150, [] {
    const RandomProduct x = random_product();
    const au::Sccs sccs = au::strongly_connected_components(x.a.graph);
    RC_ASSERT(ob::same_partition(sccs.component, ob::strong_components(ab::ProductView(x.a))));
    const au::Sccs system = au::strongly_connected_components(x.d.graph);
    RC_ASSERT(ob::same_partition(system.component, ob::strong_components(ab::SystemView(x.d))));
    // The automaton as a graph: one edge per distinct target.
    au::CsrGraph buchi;
    for (std::uint32_t s = 0; s < x.b.num_states(); ++s) {
      for (const au::Edge& e : x.b.out(au::StateId(s))) buchi.targets.push_back(e.to.value());
      buchi.offsets.push_back(static_cast<std::uint32_t>(buchi.targets.size()));
    }
    RC_ASSERT(ob::same_partition(au::strongly_connected_components(buchi).component,
                                 ob::strong_components(ab::BuchiView(x.b))));
  });
}

TEST_CASE("reachability and the hops passes are boost::breadth_first_search's", "[bgl]") {
  check_property("reachable_from on random graphs", 300, [] {
    const au::CsrGraph g = random_graph(60, 3);
    std::vector<std::uint32_t> sources;
    for (int k = uniform(1, 4); k > 0; --k) {
      sources.push_back(uniform<std::uint32_t>(0, static_cast<std::uint32_t>(g.num_vertices())));
    }
    const std::vector<bool> reached = au::reachable_from(g, sources);
    const std::vector<double> hops = ob::hops_from(ab::CsrView<std::uint32_t>(g), sources);
    for (std::uint32_t v = 0; v < g.num_vertices(); ++v) RC_ASSERT(reached[v] == (hops[v] != ob::kInf));
  });
  check_property("hops to the goals on random unit-cost products", 200, [] {
    RandomProduct x = random_product();
    x.d.edge_cost.clear();
    x.d.halt_cost.clear();
    x.d.initial_cost.clear();
    const au::Sccs sccs = au::strongly_connected_components(x.a.graph);
    au::SearchOptions options;
    options.beta = 0;  // every goal's own value is 0: the policy's cost is the hops to a goal
    options.optimal = true;  // every goal valued (by default only some are)
    const au::Policy policy = au::feedback_policy(x.a, x.d, sccs, options);
    // The goals: halting states, and accepting states on a cycle (product_search.hpp).
    std::vector<au::ProductStateId> goals;
    for (std::uint32_t p = 0; p < x.a.num_states(); ++p) {
      if (x.a.system[p] == au::Product::kStart) continue;
      if (x.a.halting[p] || (x.a.accepting[p] && !sccs.trivial[sccs.component[p]])) {
        goals.emplace_back(p);
      }
    }
    const au::CsrGraph reversed = au::reversed(x.a.graph);
    std::vector<std::uint32_t> raw_goals;
    for (const au::ProductStateId g : goals) raw_goals.push_back(g.value());
    const std::vector<double> to_goal = ob::hops_from(ab::CsrView<std::uint32_t>(reversed), raw_goals);
    for (std::uint32_t p = 0; p < x.a.num_states(); ++p) {
      if (x.a.system[p] == au::Product::kStart) {
        // Start states pay nothing to enter D' (no initial costs): their best successor's hops.
        double best = ob::kInf;
        for (const std::uint32_t t : x.a.graph.successors(p)) best = std::min(best, to_goal[t]);
        RC_ASSERT(policy.cost[p] == best);
      } else {
        RC_ASSERT(policy.cost[p] == to_goal[p]);
      }
    }
  });
}

TEST_CASE("the policy's Dijkstra passes and A* cycles are boost::dijkstra_shortest_paths'",
          "[bgl]") {
  int with_cycle_goals = 0;
  int by_kind[3] = {0, 0, 0};
  check_property("random products, unit, integral and real costs", 300, [&] {
    const RandomProduct x = random_product();
    const au::Sccs sccs = au::strongly_connected_components(x.a.graph);
    au::SearchOptions options;
    options.beta = static_cast<double>(uniform(0, 4)) / 2;
    options.optimal = true;  // the oracle's optimum at every state
    const au::Policy policy = au::feedback_policy(x.a, x.d, sccs, options);
    const ob::PolicyOracle o = ob::policy_oracle(x.a, x.d, sccs, options.beta);
    bool cycles = false;
    for (std::uint32_t p = 0; p < x.a.num_states(); ++p) {
      RC_ASSERT(ob::near(policy.cost[p], o.cost[p]));
      if (policy.own_cycle_cost[p] != ob::kInf && !x.a.halting[p]) {
        // A goal that keeps its own cycle: the A* search found a shortest cycle through it.
        cycles = true;
        RC_ASSERT(ob::near(policy.own_cycle_cost[p], o.cycle[p]));
      }
    }
    with_cycle_goals += cycles;
    ++by_kind[static_cast<int>(x.costs)];
  });
  // RapidCheck draws a new seed per run: about 40 of the 300 products have goals on cycles on
  // average (26 seen at the low end), so the bound only asserts that the A* searches ran often.
  CHECK(with_cycle_goals > 10);
  CHECK(by_kind[0] > 50);
  CHECK(by_kind[1] > 50);
  CHECK(by_kind[2] > 50);
}

TEST_CASE("the views model BGL's graph concepts", "[bgl]") {
  // A hand-made system: 0 → 1 (cost 2), 0 → 2 (cost 5), 1 → 2 (cost 1), 2 → 0 (cost 1).
  au::LetteredSystem d;
  d.graph.offsets = {0, 2, 3, 4};
  d.graph.targets = {1, 2, 2, 0};
  d.edge_cost = {2, 5, 1, 1};
  d.letter = {0, 1, 0};
  d.letters = {0, 3};
  d.initial = {0};
  const ab::SystemView g(d);
  CHECK(num_vertices(g) == 3);
  CHECK(out_degree(0u, g) == 2);
  const auto [first, last] = out_edges(0u, g);
  CHECK(std::distance(first, last) == 2);
  CHECK(target(*first, g) == 1u);
  CHECK(source(*first, g) == 0u);
  CHECK(get(get(boost::edge_weight, g), *first) == 2);
  CHECK(get(ab::label_map(g), 1u) == au::Valuation{3});
  CHECK(ob::distances_from(g, 0u) == std::vector<double>{0, 2, 3});
  CHECK(ob::hops_from(g, std::vector<std::uint32_t>{0}) == std::vector<double>{0, 1, 1});

  au::Buchi b({"a"});
  const au::StateId s0 = b.add_state(false);
  const au::StateId s1 = b.add_state(true);
  b.add_initial(s0);
  b.add_edge(s0, s1, au::Cube{1, 0});
  b.add_edge(s1, s1, au::Cube{});
  const ab::BuchiView bv(b);
  CHECK(num_vertices(bv) == 2);
  const auto [e, e_end] = out_edges(s0, bv);
  REQUIRE(e != e_end);
  CHECK(target(*e, bv) == s1);
  CHECK(get(ab::guard_map(bv), *e) == au::Cube{1, 0});
  CHECK(get(ab::accepting_map(bv), s1));
  CHECK(ob::strong_components(bv).size() == 2);

  const au::Product a = au::build_product(d, b);
  const ab::ProductView av(a);
  const au::ProductStateId p0 = a.initial.front();
  CHECK(get(ab::label_map(av), p0).first == au::Product::kStart);
  CHECK(get(get(boost::vertex_index, av), p0) == p0.index());
  CHECK(*vertices(av).first == au::ProductStateId(0));
}
