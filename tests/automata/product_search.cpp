// Optimal accepting lassos of the product and the feedback policy (paper Sec. V–VI): on small
// random products against a brute-force oracle (every simple path to every goal, every simple
// cycle through every accepting state: with nonnegative costs simple ones are optimal);
// the policy's runs against a reachability oracle; a grid against breadth-first distances;
// hand-made lassos for the structural check; the cycle-work limit and bad input; and end to end
// with the translator and build_product, the word of every plan checked by the semantics oracle.
#include "tlmp/automata/product_search.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/semantics.hpp"

#include "support/property.hpp"

using tlmp::automata::best_lasso;
using tlmp::automata::build_product;
using tlmp::automata::CsrGraph;
using tlmp::automata::feedback_policy;
using tlmp::automata::is_accepting_product_lasso;
using tlmp::automata::LetteredSystem;
using tlmp::automata::Policy;
using tlmp::automata::Product;
using tlmp::automata::ProductLasso;
using tlmp::automata::ProductStateId;
using tlmp::automata::Sccs;
using tlmp::automata::SearchLimit;
using tlmp::automata::SearchOptions;
using tlmp::test::check_property;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kStart = Product::kStart;
constexpr ProductStateId kNone = Policy::kNone;

ProductStateId id(std::uint32_t p) { return ProductStateId(p); }

std::vector<ProductStateId> ids(std::initializer_list<std::uint32_t> states) {
  std::vector<ProductStateId> out;
  for (const std::uint32_t p : states) out.push_back(id(p));
  return out;
}

/// The raw ids of a lasso's states (CsrGraph's vertices).
std::vector<std::uint32_t> raw(const std::vector<ProductStateId>& states) {
  std::vector<std::uint32_t> out;
  for (const ProductStateId p : states) out.push_back(p.value());
  return out;
}

/// A uniform draw from [lo, hi), at RapidCheck's nominal size (see tests/automata/emptiness.cpp).
template <class T>
T uniform(T lo, T hi) {
  return *rc::gen::resize(100, rc::gen::inRange<T>(lo, hi));
}

bool near(double x, double y) {
  if (x == kInf || y == kInf) return x == y;
  return std::abs(x - y) <= 1e-9 * std::max({1.0, std::abs(x), std::abs(y)});
}

CsrGraph csr(const std::vector<std::vector<std::uint32_t>>& successors) {
  CsrGraph g;
  for (const auto& out : successors) {
    g.targets.insert(g.targets.end(), out.begin(), out.end());
    g.offsets.push_back(static_cast<std::uint32_t>(g.targets.size()));
  }
  return g;
}

bool has_edge(const CsrGraph& g, std::uint32_t p, std::uint32_t p2) {
  const auto out = g.successors(p);
  return std::find(out.begin(), out.end(), p2) != out.end();
}

/// The SCCs from the transitive closure (Floyd–Warshall), independent of Tarjan.
Sccs closure_sccs(const CsrGraph& g) {
  const std::size_t n = g.num_vertices();
  std::vector<std::vector<bool>> reach(n, std::vector<bool>(n, false));
  for (std::uint32_t p = 0; p < n; ++p) {
    for (std::uint32_t t : g.successors(p)) reach[p][t] = true;
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (reach[i][k] && reach[k][j]) reach[i][j] = true;
      }
    }
  }
  Sccs s;
  constexpr std::uint32_t kUnassigned = ~std::uint32_t{0};
  s.component.assign(n, kUnassigned);
  for (std::size_t i = 0; i < n; ++i) {
    if (s.component[i] != kUnassigned) continue;
    const std::uint32_t c = s.count++;
    std::size_t members = 0;
    for (std::size_t j = i; j < n; ++j) {
      if (j == i || (reach[i][j] && reach[j][i])) {
        s.component[j] = c;
        ++members;
      }
    }
    s.trivial.push_back(members == 1 && !reach[i][i]);
  }
  return s;
}

// ---- random products and the brute-force oracle ----

enum class CostKind { Unit, Integral, PositiveIntegral, Real };

struct Instance {
  Product a;
  LetteredSystem d;
  Sccs sccs;
  SearchOptions options;
  CostKind kind = CostKind::Unit;
  /// Every cost is a small dyadic rational: the oracle's sums are exact, ties are real ties.
  bool exact() const { return kind != CostKind::Real; }
};

double random_cost(CostKind kind) {
  switch (kind) {
    case CostKind::Unit:
    case CostKind::Integral: return uniform(0, 5);
    case CostKind::PositiveIntegral: return uniform(1, 5);
    case CostKind::Real: return uniform(0, 10000) / 1000.0;
  }
  return 0;
}

/// D with 1–5 states and up to 3 successors each (self-loops allowed); product states over it
/// (several may share a system state), each with up to 3 of the edges D allows; optionally 1–2
/// Start states with edges to product states over D's initial states; random accepting and
/// halting flags and costs.
Instance random_instance() {
  Instance x;
  x.kind = static_cast<CostKind>(uniform(0, 4));
  const auto m = uniform<std::uint32_t>(1, 6);
  std::vector<std::vector<std::uint32_t>> system_out(m);
  for (auto& out : system_out) {
    const auto degree = uniform(0, 4);
    for (int k = 0; k < degree; ++k) {
      const auto t = uniform<std::uint32_t>(0, m);
      if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
    }
  }
  x.d.graph = csr(system_out);
  x.d.letter.assign(m, 0);
  x.d.letters = {0};
  if (x.kind != CostKind::Unit) {
    for (std::size_t e = 0; e < x.d.graph.num_edges(); ++e)
      x.d.edge_cost.push_back(random_cost(x.kind));
  }
  if (uniform(0, 3) != 0) {
    for (std::uint32_t q = 0; q < m; ++q) x.d.halt_cost.push_back(random_cost(x.kind));
  }

  const bool with_start = uniform(0, 3) == 0;
  const std::uint32_t starts = with_start ? uniform<std::uint32_t>(1, 3) : 0;
  const auto ordinary = uniform<std::uint32_t>(1, 8);
  const std::uint32_t n = starts + ordinary;
  x.a.system.assign(starts, kStart);
  for (std::uint32_t p = 0; p < ordinary; ++p) x.a.system.push_back(uniform<std::uint32_t>(0, m));
  x.a.buchi.assign(n, 0);
  x.a.accepting.assign(n, false);
  x.a.halting.assign(n, false);
  for (std::uint32_t p = 0; p < n; ++p) {
    x.a.accepting[p] = uniform(0, 5) < 2;
    x.a.halting[p] = p >= starts && uniform(0, 4) == 0;
  }
  if (with_start) {
    for (std::uint32_t q = 0; q < m; ++q) {
      if (uniform(0, 2) == 0) x.d.initial.push_back(q);
    }
    if (x.d.initial.empty()) x.d.initial.push_back(uniform<std::uint32_t>(0, m));
    if (uniform(0, 2) == 0) {
      for (std::size_t i = 0; i < x.d.initial.size(); ++i)
        x.d.initial_cost.push_back(random_cost(x.kind));
    }
  }

  std::vector<std::vector<std::uint32_t>> out(n);
  for (std::uint32_t p = 0; p < n; ++p) {
    std::vector<std::uint32_t> allowed;
    for (std::uint32_t t = starts; t < n; ++t) {
      const std::uint32_t q = x.a.system[p];
      const std::uint32_t q2 = x.a.system[t];
      const bool ok =
          q == kStart ? std::find(x.d.initial.begin(), x.d.initial.end(), q2) != x.d.initial.end()
                      : has_edge(x.d.graph, q, q2);
      if (ok) allowed.push_back(t);
    }
    const auto degree = uniform(0, 4);
    for (int k = 0; k < degree && !allowed.empty(); ++k) {
      const auto t = allowed[uniform<std::size_t>(0, allowed.size())];
      if (std::find(out[p].begin(), out[p].end(), t) == out[p].end()) out[p].push_back(t);
    }
  }
  x.a.graph = csr(out);
  if (with_start) {
    for (std::uint32_t p = 0; p < starts; ++p) x.a.initial.push_back(id(p));
  } else {
    for (std::uint32_t p = 0; p < n; ++p) {
      if (uniform(0, 3) == 0) x.a.initial.push_back(id(p));
    }
    if (x.a.initial.empty() && uniform(0, 8) != 0)
      x.a.initial.push_back(id(uniform<std::uint32_t>(0, n)));
  }
  x.a.system_states = m;
  x.a.buchi_states = 1;
  x.sccs = closure_sccs(x.a.graph);
  const double betas[] = {0, 0.5, 1, 2};
  x.options.beta = x.kind == CostKind::Real && uniform(0, 2) == 0 ? uniform(0, 3000) / 1000.0
                                                                  : betas[uniform(0, 4)];
  x.options.optimal = true;  // the oracle's optimum everywhere; the default mode has its own test
  return x;
}

/// The cost of product edge p → p' as the header defines it, recomputed from D.
double edge_cost(const Instance& x, std::uint32_t p, std::uint32_t p2) {
  const std::uint32_t q = x.a.system[p];
  const std::uint32_t q2 = x.a.system[p2];
  if (q == kStart) {
    const auto it = std::find(x.d.initial.begin(), x.d.initial.end(), q2);
    REQUIRE(it != x.d.initial.end());
    return x.d.initial_cost.empty() ? 0 : x.d.initial_cost[it - x.d.initial.begin()];
  }
  if (x.d.edge_cost.empty()) return 1;
  for (std::uint32_t e = x.d.graph.first_edge(q); e < x.d.graph.end_edge(q); ++e) {
    if (x.d.graph.targets[e] == q2) return x.d.edge_cost[e];
  }
  FAIL("no system edge");
  return kInf;
}

double halt_cost(const Instance& x, std::uint32_t p) {
  return x.d.halt_cost.empty() ? 0 : x.d.halt_cost[x.a.system[p]];
}

/// What the brute force finds: per state the optimal lasso cost, per goal its own cycle cost.
struct Oracle {
  std::vector<double> cost;
  std::vector<double> own;  ///< halt cost or cheapest cycle; +inf for non-goals
};

/// The cheapest simple cycle through g (every simple path from g closed by an edge into g).
double cheapest_cycle(const Instance& x, std::uint32_t g) {
  double best = kInf;
  std::vector<bool> on_path(x.a.num_states(), false);
  std::function<void(std::uint32_t, double)> extend = [&](std::uint32_t u, double c) {
    on_path[u] = true;
    for (std::uint32_t v : x.a.graph.successors(u)) {
      const double cv = c + edge_cost(x, u, v);
      if (v == g)
        best = std::min(best, cv);
      else if (!on_path[v])
        extend(v, cv);
    }
    on_path[u] = false;
  };
  extend(g, 0);
  return best;
}

Oracle brute_force(const Instance& x) {
  const auto n = static_cast<std::uint32_t>(x.a.num_states());
  Oracle o;
  o.own.assign(n, kInf);
  for (std::uint32_t g = 0; g < n; ++g) {
    if (x.a.system[g] == kStart) continue;
    if (x.a.halting[g])
      o.own[g] = halt_cost(x, g);
    else if (x.a.accepting[g])
      o.own[g] = cheapest_cycle(x, g);
  }
  o.cost.assign(n, kInf);
  for (std::uint32_t p = 0; p < n; ++p) {
    std::vector<bool> on_path(n, false);
    std::function<void(std::uint32_t, double)> extend = [&](std::uint32_t u, double c) {
      if (o.own[u] != kInf) o.cost[p] = std::min(o.cost[p], c + x.options.beta * o.own[u]);
      on_path[u] = true;
      for (std::uint32_t v : x.a.graph.successors(u)) {
        if (!on_path[v]) extend(v, c + edge_cost(x, u, v));
      }
      on_path[u] = false;
    };
    extend(p, 0);
  }
  return o;
}

/// States from which some goal is reachable (a closure independent of the costs).
std::vector<bool> can_reach_goal(const Instance& x, const Oracle& o) {
  const std::size_t n = x.a.num_states();
  std::vector<bool> reach(n, false);
  for (std::size_t p = 0; p < n; ++p) reach[p] = o.own[p] != kInf;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::uint32_t p = 0; p < n; ++p) {
      if (reach[p]) continue;
      for (std::uint32_t t : x.a.graph.successors(p)) {
        if (reach[t]) {
          reach[p] = true;
          changed = true;
          break;
        }
      }
    }
  }
  return reach;
}

/// The policy's cost at p compared with the oracle, and its own-goal choice.
void check_policy_state(const Instance& x, const Oracle& o, const Policy& policy, std::uint32_t p) {
  RC_ASSERT(near(policy.cost[p], o.cost[p]));
  RC_ASSERT((policy.next[p] == kNone) == (o.cost[p] == kInf));
  if (o.cost[p] == kInf) return;
  const double beta = x.options.beta;
  double through_successor = kInf;  // the best lasso that leaves p first
  for (std::uint32_t t : x.a.graph.successors(p)) {
    through_successor = std::min(through_successor, edge_cost(x, p, t) + o.cost[t]);
  }
  if (policy.own_cycle_cost[p] != kInf) {
    RC_ASSERT(o.own[p] != kInf);
    RC_ASSERT(near(policy.own_cycle_cost[p], o.own[p]));
    RC_ASSERT(near(beta * policy.own_cycle_cost[p], o.cost[p]));
    if (x.a.halting[p])
      RC_ASSERT(policy.next[p] == id(p));
    else
      RC_ASSERT(has_edge(x.a.graph, p, policy.next[p].value()));
  } else {
    const std::uint32_t next = policy.next[p].value();
    RC_ASSERT(has_edge(x.a.graph, p, next));
    RC_ASSERT(near(edge_cost(x, p, next) + o.cost[next], o.cost[p]));
  }
  if (x.exact()) {
    // Exact sums: a goal keeps its own lasso on ties, and otherwise the smallest optimal
    // successor is next (every path through an optimal successor settles it before p when no
    // edge costs 0; Start states choose among their successors directly).
    const bool own_optimal = o.own[p] != kInf && beta * o.own[p] <= through_successor;
    RC_ASSERT((policy.own_cycle_cost[p] != kInf) == own_optimal);
    const bool positive = x.kind != CostKind::Integral || x.a.system[p] == kStart;
    if (!own_optimal && positive) {
      std::uint32_t smallest = kNone.value();
      for (std::uint32_t t : x.a.graph.successors(p)) {
        if (edge_cost(x, p, t) + o.cost[t] == o.cost[p]) smallest = std::min(smallest, t);
      }
      RC_ASSERT(policy.next[p] == id(smallest));
    }
  } else if (o.own[p] != kInf && beta * o.own[p] < through_successor - 1e-6) {
    RC_ASSERT(policy.own_cycle_cost[p] != kInf);
  }
}

/// Following `next` from p for 3n steps takes edges of A (or the stutter loop of a halting
/// state) and, once periodic (after n steps at most), visits an accepting state or halts.
void check_policy_run(const Instance& x, const Policy& policy, std::uint32_t p) {
  const std::size_t n = x.a.num_states();
  bool accepting_or_halted = false;
  for (std::size_t step = 0; step < 3 * n; ++step) {
    RC_ASSERT(policy.next[p] != kNone);
    const std::uint32_t next = policy.next[p].value();
    const bool halts = next == p && x.a.halting[p] && x.a.system[p] != kStart;
    RC_ASSERT((halts || has_edge(x.a.graph, p, next)));
    if (step >= n && (halts || x.a.accepting[p])) accepting_or_halted = true;
    p = next;
  }
  RC_ASSERT(accepting_or_halted);
}

/// The lasso's costs recomputed edge by edge, and its cost against the oracle.
void check_lasso(const Instance& x, const Oracle& o, const ProductLasso& lasso, double expected,
                 std::optional<ProductStateId> from) {
  RC_ASSERT(is_accepting_product_lasso(x.a, lasso, from));
  std::vector<std::uint32_t> run = raw(lasso.prefix);
  const std::vector<std::uint32_t> lasso_cycle = raw(lasso.cycle);
  run.push_back(lasso_cycle.front());
  double prefix = 0;
  for (std::size_t i = 0; i + 1 < run.size(); ++i) {
    RC_ASSERT(has_edge(x.a.graph, run[i], run[i + 1]));
    prefix += edge_cost(x, run[i], run[i + 1]);
  }
  double cycle = 0;
  if (lasso.halts) {
    RC_ASSERT(lasso.cycle.size() == 1u);
    RC_ASSERT(x.a.halting[lasso_cycle.front()]);
    cycle = halt_cost(x, lasso_cycle.front());
  } else {
    for (std::size_t i = 0; i < lasso.cycle.size(); ++i) {
      const std::uint32_t u = lasso_cycle[i];
      const std::uint32_t v = lasso_cycle[(i + 1) % lasso_cycle.size()];
      RC_ASSERT(has_edge(x.a.graph, u, v));
      cycle += edge_cost(x, u, v);
    }
    RC_ASSERT(x.a.accepting[lasso_cycle.front()]);
    RC_ASSERT(!x.a.halting[lasso_cycle.front()]);
    RC_ASSERT(near(cycle, o.own[lasso_cycle.front()]));
  }
  RC_ASSERT(near(lasso.prefix_cost, prefix));
  RC_ASSERT(near(lasso.cycle_cost, cycle));
  RC_ASSERT(near(lasso.cost, prefix + x.options.beta * cycle));
  RC_ASSERT(near(lasso.cost, expected));
}

/// All checks on one instance; returns the best lasso from the initial states.
std::optional<ProductLasso> check_instance(const Instance& x) {
  const Oracle o = brute_force(x);
  const Policy policy = feedback_policy(x.a, x.d, x.sccs, x.options);
  const auto n = static_cast<std::uint32_t>(x.a.num_states());
  RC_ASSERT(policy.cost.size() == n);
  const std::vector<bool> reach = can_reach_goal(x, o);
  for (std::uint32_t p = 0; p < n; ++p) {
    RC_ASSERT(policy.can_accept(id(p)) == reach[p]);
    check_policy_state(x, o, policy, p);
    if (policy.can_accept(id(p))) check_policy_run(x, policy, p);
    const auto lasso = best_lasso(x.a, x.d, policy, x.options, id(p));
    RC_ASSERT(lasso.has_value() == reach[p]);
    if (lasso) check_lasso(x, o, *lasso, o.cost[p], id(p));
  }
  double best = kInf;
  for (const ProductStateId p : x.a.initial) best = std::min(best, o.cost[p.index()]);
  const auto lasso = best_lasso(x.a, x.d, policy, x.options);
  RC_ASSERT(lasso.has_value() == (best != kInf));
  if (lasso) check_lasso(x, o, *lasso, best, std::nullopt);
  return lasso;
}

// ---- hand-made products ----

/// A product over itself: system[p] = p, D's graph = A's graph, no Start state.
struct Plain {
  Product a;
  LetteredSystem d;
  Sccs sccs;
};

/// The SCCs come from the closure oracle, or from Tarjan for large graphs without accepting
/// states (where they cannot matter).
Plain plain(const std::vector<std::vector<std::uint32_t>>& out, std::vector<bool> accepting,
            std::vector<bool> halting, std::vector<std::uint32_t> initial, bool large = false) {
  Plain x;
  const auto n = static_cast<std::uint32_t>(out.size());
  x.a.graph = csr(out);
  for (std::uint32_t p = 0; p < n; ++p) x.a.system.push_back(p);
  x.a.buchi.assign(n, 0);
  x.a.accepting = std::move(accepting);
  x.a.halting = std::move(halting);
  for (const std::uint32_t p : initial) x.a.initial.push_back(id(p));
  x.a.system_states = n;
  x.a.buchi_states = 1;
  x.d.graph = x.a.graph;
  x.d.letter.assign(n, 0);
  x.d.letters = {0};
  x.sccs =
      large ? tlmp::automata::strongly_connected_components(x.a.graph) : closure_sccs(x.a.graph);
  return x;
}

// ---- labelled transition systems for the end-to-end tests ----

struct Lts {
  std::vector<std::vector<std::uint32_t>> out;
  std::vector<std::vector<std::string>> labels;
  std::vector<std::uint32_t> initial;

  std::size_t num_states() const { return out.size(); }
  const std::vector<std::uint32_t>& initial_states() const { return initial; }
  const std::vector<std::uint32_t>& successors(std::uint32_t q) const { return out[q]; }
  const std::vector<std::string>& label(std::uint32_t q) const { return labels[q]; }
};

Lts ring(std::size_t n) {
  Lts d;
  for (std::uint32_t q = 0; q < n; ++q) {
    d.out.push_back(
        {static_cast<std::uint32_t>((q + 1) % n), static_cast<std::uint32_t>((q + n - 1) % n)});
  }
  d.labels.assign(n, {});
  d.initial = {0};
  return d;
}

Lts grid(std::uint32_t w, std::uint32_t h) {
  Lts d;
  for (std::uint32_t y = 0; y < h; ++y) {
    for (std::uint32_t x = 0; x < w; ++x) {
      std::vector<std::uint32_t> out;
      if (x > 0) out.push_back(y * w + x - 1);
      if (x + 1 < w) out.push_back(y * w + x + 1);
      if (y > 0) out.push_back((y - 1) * w + x);
      if (y + 1 < h) out.push_back((y + 1) * w + x);
      d.out.push_back(out);
    }
  }
  d.labels.assign(w * h, {});
  d.initial = {0};
  return d;
}

tlmp::logic::Letter letter(const Lts& d, std::uint32_t q) {
  return {d.labels[q].begin(), d.labels[q].end()};
}

/// The word the plan makes D produce: the labels of the system states along prefix and cycle
/// (Start dropped), the halting state's label forever when the lasso halts.
tlmp::logic::LassoWord word_of(const Lts& d, const Product& a, const ProductLasso& lasso) {
  tlmp::logic::LassoWord w;
  for (const std::uint32_t p : raw(lasso.prefix)) {
    if (a.system[p] != kStart) w.prefix.push_back(letter(d, a.system[p]));
  }
  for (const std::uint32_t p : raw(lasso.cycle)) w.cycle.push_back(letter(d, a.system[p]));
  return w;
}

struct Plan {
  Product a;
  LetteredSystem d;
  Policy policy;
  std::optional<ProductLasso> lasso;
};

Plan plan(const Lts& lts, tlmp::logic::Formula f) {
  Plan p;
  const auto b = tlmp::automata::translate(f);
  p.d = tlmp::automata::lettered_system(lts, b);
  p.a = build_product(p.d, b);
  const Sccs sccs = tlmp::automata::strongly_connected_components(p.a.graph);
  p.policy = feedback_policy(p.a, p.d, sccs);
  p.lasso = best_lasso(p.a, p.d, p.policy);
  return p;
}

/// 1 … max_states - 1 states with min_degree … 2 edges each (fewer when a repeated edge is
/// dropped, unless `repeats`), each of a, b in a label with probability 1/2, one initial state.
Lts random_lts(std::uint32_t max_states, bool repeats, int min_degree = 0) {
  const std::vector<std::string> props = {"a", "b"};
  Lts d;
  const auto n = uniform<std::uint32_t>(1, max_states);
  d.out.resize(n);
  d.labels.resize(n);
  for (std::uint32_t q = 0; q < n; ++q) {
    const auto degree = uniform(min_degree, 3);
    for (int k = 0; k < degree; ++k) {
      const auto t = uniform<std::uint32_t>(0, n);
      if (repeats || std::find(d.out[q].begin(), d.out[q].end(), t) == d.out[q].end()) {
        d.out[q].push_back(t);
      }
    }
    for (const auto& name : props) {
      if (uniform(0, 2) == 0) d.labels[q].push_back(name);
    }
  }
  d.initial = {uniform<std::uint32_t>(0, n)};
  return d;
}

/// A random LTL formula without next over a and b, of up to `max_size` nodes (logged).
tlmp::logic::Formula random_plan_formula(std::size_t max_size) {
  std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
  const std::vector<std::string> props = {"a", "b"};
  const auto f = tlmp::logic::random_formula(rng, props, uniform<std::size_t>(1, max_size),
                                             tlmp::logic::OperatorWeights::ltl_without_next());
  RC_LOG() << tlmp::logic::to_string(f) << "\n";
  return f;
}

/// Whether some run of `d` from an initial state of at most `max_length` states, closed into
/// a cycle by an edge or halting in its last state, produces a word satisfying f.
bool some_short_run_satisfies(const Lts& d, tlmp::logic::Formula f, std::size_t max_length) {
  std::vector<std::uint32_t> path;
  std::function<bool()> extend = [&]() {
    tlmp::logic::LassoWord halting;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) halting.prefix.push_back(letter(d, path[i]));
    halting.cycle = {letter(d, path.back())};
    if (tlmp::logic::evaluate(f, halting)) return true;
    for (std::size_t j = 0; j < path.size(); ++j) {
      if (std::find(d.out[path.back()].begin(), d.out[path.back()].end(), path[j]) ==
          d.out[path.back()].end()) {
        continue;
      }
      tlmp::logic::LassoWord w;
      for (std::size_t i = 0; i < j; ++i) w.prefix.push_back(letter(d, path[i]));
      for (std::size_t i = j; i < path.size(); ++i) w.cycle.push_back(letter(d, path[i]));
      if (tlmp::logic::evaluate(f, w)) return true;
    }
    if (path.size() == max_length) return false;
    for (std::uint32_t t : d.out[path.back()]) {
      path.push_back(t);
      if (extend()) return true;
      path.pop_back();
    }
    return false;
  };
  for (std::uint32_t q0 : d.initial) {
    path = {q0};
    if (extend()) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("policy and best lassos match the brute-force optimum on random products",
          "[product_search]") {
  // What the cases covered, so that the property cannot pass vacuously.
  std::map<CostKind, int> planned;
  int from_start = 0;
  int halting_plans = 0;
  int cycle_plans = 0;
  check_property("costs, own goals, runs and lassos from every state", 400, [&] {
    const Instance x = random_instance();
    const auto lasso = check_instance(x);
    if (!lasso) return;
    ++planned[x.kind];
    if (x.a.system[(lasso->prefix.empty() ? lasso->cycle[0] : lasso->prefix[0]).index()] == kStart) {
      ++from_start;
    }
    ++(lasso->halts ? halting_plans : cycle_plans);
  });
  for (CostKind k :
       {CostKind::Unit, CostKind::Integral, CostKind::PositiveIntegral, CostKind::Real}) {
    CHECK(planned[k] > 10);
  }
  CHECK(from_start > 10);
  CHECK(halting_plans > 10);
  CHECK(cycle_plans > 10);
}

TEST_CASE("the default search: accepting lassos, never below the optimum, the guarantee kept",
          "[product_search]") {
  // Without SearchOptions::optimal only some goals get their cycles. From every state from
  // which an accepting run exists the policy still leads to one (the feedback guarantee), every
  // lasso is an accepting lasso of A whose cost is the policy's value and at least the
  // brute-force optimum, and the plan from the initial states is the optimum whenever the
  // policy says it is proven.
  int plans = 0;
  int proven = 0;
  check_property("default mode against the brute-force oracle", 400, [&] {
    Instance x = random_instance();
    x.options.optimal = false;
    const std::size_t candidates[] = {0, 1, 32};
    x.options.candidate_cycles = candidates[uniform(0, 3)];
    const Oracle o = brute_force(x);
    const Policy policy = feedback_policy(x.a, x.d, x.sccs, x.options);
    const std::vector<bool> reach = can_reach_goal(x, o);
    const auto n = static_cast<std::uint32_t>(x.a.num_states());
    for (std::uint32_t p = 0; p < n; ++p) {
      RC_ASSERT(policy.can_accept(id(p)) == reach[p]);
      if (!reach[p]) continue;
      check_policy_run(x, policy, p);
      RC_ASSERT(policy.cost[p] >= o.cost[p] - 1e-9 * std::max(1.0, o.cost[p]));
      const auto lasso = best_lasso(x.a, x.d, policy, x.options, id(p));
      RC_ASSERT(lasso.has_value());
      check_lasso(x, o, *lasso, policy.cost[p], id(p));
    }
    double best = kInf;
    for (const ProductStateId p : x.a.initial) best = std::min(best, o.cost[p.index()]);
    const auto lasso = best_lasso(x.a, x.d, policy, x.options);
    RC_ASSERT(lasso.has_value() == (best != kInf));
    if (!lasso) return;
    ++plans;
    RC_ASSERT(lasso->cost >= best - 1e-9 * std::max(1.0, best));
    if (policy.optimal_from_initial) {
      ++proven;
      RC_ASSERT(near(lasso->cost, best));
    }
  });
  CHECK(plans > 100);
  CHECK(proven > 50);
}

TEST_CASE("the breadth-first pass of unit costs equals the bucket-queue pass",
          "[product_search]") {
  // With D's edge costs left implicit (unit) and integral goal values the backward pass runs
  // breadth-first, level by level; with the same costs written out as 1.0 it runs on Dial's
  // bucket queue. Values, own goals and the successors of the other states must agree (a
  // goal's own cycle may differ between the cycle searches: BFS and Dijkstra break ties their
  // own way among equally short cycles).
  int compared = 0;
  check_property("same values and ties on random unit-cost products", 400, [&] {
    Instance x = random_instance();
    if (x.kind != CostKind::Unit || x.options.beta == 0.5) return;  // integral goal values only
    Instance y = x;
    y.d.edge_cost.assign(y.d.graph.num_edges(), 1.0);
    const Policy bfs = feedback_policy(x.a, x.d, x.sccs, x.options);
    const Policy bucket = feedback_policy(y.a, y.d, y.sccs, y.options);
    RC_ASSERT(bfs.cost == bucket.cost);
    RC_ASSERT(bfs.own_cycle_cost == bucket.own_cycle_cost);
    for (std::uint32_t p = 0; p < x.a.num_states(); ++p) {
      if (bfs.own_cycle_cost[p] == kInf) RC_ASSERT(bfs.next[p] == bucket.next[p]);
    }
    ++compared;
  });
  CHECK(compared > 20);
}

TEST_CASE("needs_sccs and halting_policy", "[product_search]") {
  SECTION("on random products: the same policy whenever every accepting state halts") {
    int same = 0;
    int refused = 0;
    check_property("halting_policy agrees or refuses", 300, [&] {
      const Instance x = random_instance();
      bool lacks_loop = false;
      for (std::uint32_t p = 0; p < x.a.num_states(); ++p) {
        lacks_loop = lacks_loop || (x.a.accepting[p] && !x.a.halting[p] && x.a.system[p] != kStart);
      }
      RC_ASSERT(tlmp::automata::needs_sccs(x.a) == lacks_loop);
      if (lacks_loop) {
        RC_ASSERT_THROWS_AS(tlmp::automata::halting_policy(x.a, x.d, x.options),
                            std::invalid_argument);
        ++refused;
        return;
      }
      const Policy with = feedback_policy(x.a, x.d, x.sccs, x.options);
      const Policy without = tlmp::automata::halting_policy(x.a, x.d, x.options);
      RC_ASSERT(with.cost == without.cost);
      RC_ASSERT(with.next == without.next);
      RC_ASSERT(with.own_cycle_cost == without.own_cycle_cost);
      ++same;
    });
    CHECK(same > 20);
    CHECK(refused > 20);
  }
  SECTION("on translated formulas: co-safe tasks need no SCCs, recurrences do") {
    const Lts g = grid(6, 5);
    Lts labelled = g;
    labelled.labels.assign(30, {});
    labelled.labels[0] = {"a"};
    labelled.labels[29] = {"b"};
    labelled.labels[5] = {"c"};
    labelled.initial = {14};
    for (const char* text : {"F a & F b & F c", "F(a & F b)", "F a & G !c", "!c U b"}) {
      INFO(text);
      const Plan p = plan(labelled, tlmp::logic::parse_formula_or_throw(text));
      CHECK_FALSE(tlmp::automata::needs_sccs(p.a));
      REQUIRE(p.lasso);
      const Policy without = tlmp::automata::halting_policy(p.a, p.d);
      CHECK(without.cost == p.policy.cost);
      CHECK(without.next == p.policy.next);
    }
    for (const char* text : {"G F a & G F b", "G F a & G F b & G F c"}) {
      INFO(text);
      const Plan p = plan(labelled, tlmp::logic::parse_formula_or_throw(text));
      CHECK(tlmp::automata::needs_sccs(p.a));
      CHECK_THROWS_AS(tlmp::automata::halting_policy(p.a, p.d), std::invalid_argument);
    }
  }
}

TEST_CASE("hand-made products have the expected plans", "[product_search]") {
  SECTION("a cheap far cycle beats a near expensive halt") {
    // 0 → 1 (halting, halt cost 10); 0 → 2 → 3 → 2 with 3 accepting.
    Plain x = plain({{1, 2}, {}, {3}, {2}}, {false, false, false, true},
                    {false, true, false, false}, {0});
    x.d.halt_cost = {0, 10, 0, 0};
    const Policy policy = feedback_policy(x.a, x.d, x.sccs);
    CHECK(policy.cost == std::vector<double>{4, 10, 3, 2});
    CHECK(policy.next == ids({2, 1, 3, 2}));
    CHECK(policy.own_cycle_cost[1] == 10);
    CHECK(policy.own_cycle_cost[3] == 2);
    CHECK(policy.own_cycle_cost[2] == kInf);
    CHECK(policy.halts_at(id(1)));
    const auto lasso = best_lasso(x.a, x.d, policy);
    REQUIRE(lasso);
    CHECK(lasso->prefix == ids({0, 2}));
    CHECK(lasso->cycle == ids({3, 2}));
    CHECK_FALSE(lasso->halts);
    CHECK(lasso->prefix_cost == 2);
    CHECK(lasso->cycle_cost == 2);
    CHECK(lasso->cost == 4);
    SECTION("with beta = 5 halting wins") {
      SearchOptions options;
      options.beta = 5;  // halting: 1 + 50; the cycle: 2 + 10
      const Policy p5 = feedback_policy(x.a, x.d, x.sccs, options);
      CHECK(p5.cost[0] == 12);
      x.d.halt_cost[1] = 1;  // now halting: 1 + 5
      const Policy p5h = feedback_policy(x.a, x.d, x.sccs, options);
      CHECK(p5h.cost[0] == 6);
      const auto halt = best_lasso(x.a, x.d, p5h, options);
      REQUIRE(halt);
      CHECK(halt->halts);
      CHECK(halt->prefix == ids({0}));
      CHECK(halt->cycle == ids({1}));
      CHECK(halt->cost == 6);
    }
  }
  SECTION("no goal reachable: infinite cost and no lasso") {
    Plain x = plain({{1}, {0}, {2}}, {false, false, true}, {false, false, false}, {0});
    const Policy policy = feedback_policy(x.a, x.d, x.sccs);
    CHECK_FALSE(policy.can_accept(id(0)));
    CHECK_FALSE(policy.can_accept(id(1)));
    CHECK(policy.cost[2] == 1);  // accepting self-loop
    CHECK(policy.next[0] == Policy::kNone);
    CHECK_FALSE(best_lasso(x.a, x.d, policy).has_value());
    const auto from2 = best_lasso(x.a, x.d, policy, {}, id(2));
    REQUIRE(from2);
    CHECK(from2->prefix.empty());
    CHECK(from2->cycle == ids({2}));
    CHECK_FALSE(from2->halts);
  }
  SECTION("a Start state pays the initial costs") {
    // Product: 0 = (Start, s0) → 1 = (q0, s), 2 = (q1, s); both halting; D: q0, q1, initial
    // costs 5 and 2, halt costs 0 and 4.
    Product a;
    a.graph = csr({{1, 2}, {}, {}});
    a.system = {kStart, 0, 1};
    a.buchi = {0, 0, 0};
    a.accepting = {false, false, false};
    a.halting = {false, true, true};
    a.initial = ids({0});
    a.system_states = 2;
    a.buchi_states = 1;
    LetteredSystem d;
    d.graph = csr({{}, {}});
    d.letter = {0, 0};
    d.letters = {0};
    d.initial = {0, 1};
    d.initial_cost = {5, 2};
    d.halt_cost = {0, 4};
    const Sccs sccs = closure_sccs(a.graph);
    const Policy policy = feedback_policy(a, d, sccs);
    CHECK(policy.cost == std::vector<double>{5, 0, 4});
    CHECK(policy.next[0] == id(1));  // 5 + 0 < 2 + 4
    const auto lasso = best_lasso(a, d, policy);
    REQUIRE(lasso);
    CHECK(lasso->prefix == ids({0}));
    CHECK(lasso->cycle == ids({1}));
    CHECK(lasso->prefix_cost == 5);
    d.initial_cost = {6, 2};  // a tie at 6: the smaller successor
    const Policy tie = feedback_policy(a, d, sccs);
    CHECK(tie.cost[0] == 6);
    CHECK(tie.next[0] == id(1));
  }
}

TEST_CASE("zero-cost edges into a goal of a larger value than the first one", "[product_search]") {
  // 1 (halts, cost 0) ← 0 (edge 6); 2 (halts, cost 5) ← 3 (edge 0) ← 4 (edge 1). The bucket
  // queue holds state 0 at 6 when goal 2 is settled at 5 and queues state 3 at 5 again.
  Plain x = plain({{1}, {}, {}, {2}, {3}}, std::vector<bool>(5, false),
                  {false, true, true, false, false}, {4});
  x.d.edge_cost = {6, 0, 1};
  x.d.halt_cost = {0, 0, 5, 0, 0};
  const Policy policy = feedback_policy(x.a, x.d, x.sccs);
  CHECK(policy.cost == std::vector<double>{6, 0, 5, 5, 6});
  CHECK(policy.next == ids({1, 1, 2, 2, 3}));
}

TEST_CASE("the policy on a grid is the breadth-first distance to the halting states",
          "[product_search]") {
  const std::uint32_t w = 60;
  const std::uint32_t h = 50;
  const Lts g = grid(w, h);
  const std::uint32_t n = w * h;
  std::vector<bool> halting(n, false);
  std::mt19937_64 rng(7);
  for (std::uint32_t p = 0; p < n; ++p) halting[p] = rng() % 97 == 0;
  Plain x = plain(g.out, std::vector<bool>(n, false), halting, {0}, true);
  // The oracle: breadth-first search from every halting state (the grid is symmetric).
  std::vector<double> dist(n, kInf);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t p = 0; p < n; ++p) {
    if (halting[p]) {
      dist[p] = 0;
      queue.push_back(p);
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    for (std::uint32_t t : g.out[queue[head]]) {
      if (dist[t] == kInf) {
        dist[t] = dist[queue[head]] + 1;
        queue.push_back(t);
      }
    }
  }
  SECTION("unit costs") {
    const Policy policy = feedback_policy(x.a, x.d, x.sccs);
    CHECK(policy.cost == dist);
    for (std::uint32_t p = 0; p < n; ++p) {
      if (halting[p])
        REQUIRE(policy.next[p] == id(p));
      else
        REQUIRE(dist[policy.next[p].index()] == dist[p] - 1);
    }
  }
  SECTION("every edge costs 3, halting costs 2, beta 0.5") {
    x.d.edge_cost.assign(x.d.graph.num_edges(), 3);
    x.d.halt_cost.assign(n, 2);
    SearchOptions options;
    options.beta = 0.5;
    const Policy policy = feedback_policy(x.a, x.d, x.sccs, options);
    for (std::uint32_t p = 0; p < n; ++p) REQUIRE(policy.cost[p] == 3 * dist[p] + 1);
  }
}

TEST_CASE("is_accepting_product_lasso checks the structure", "[product_search]") {
  // 0 → 1 → 2 → 1, 2 accepting; 3 halting, 0 → 3; 4 isolated.
  Plain x = plain({{1, 3}, {2}, {1}, {}, {}}, {false, false, true, false, false},
                  {false, false, false, true, false}, {0});
  const auto lasso = [](std::initializer_list<std::uint32_t> prefix,
                        std::initializer_list<std::uint32_t> cycle, bool halts = false) {
    ProductLasso l;
    l.prefix = ids(prefix);
    l.cycle = ids(cycle);
    l.halts = halts;
    return l;
  };
  CHECK(is_accepting_product_lasso(x.a, lasso({0}, {1, 2})));
  CHECK(is_accepting_product_lasso(x.a, lasso({0, 1}, {2, 1})));
  CHECK(is_accepting_product_lasso(x.a, lasso({0}, {3}, true)));
  CHECK(is_accepting_product_lasso(x.a, lasso({}, {1, 2}), id(1)));
  CHECK(is_accepting_product_lasso(x.a, lasso({2}, {1, 2}), id(2)));
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({}, {1, 2})));         // 1 is not initial
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({0}, {1, 2}), id(1)));    // not from 1
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({0}, {2, 1})));        // no edge 0 → 2
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({0, 1}, {2})));        // 2 → 2 missing
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({0}, {1})));           // 1 → 1 missing
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({0}, {3})));           // stutter needs halts
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({0, 1}, {2}, true)));  // 2 does not halt
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({0}, {3, 3}, true)));
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({0}, {})));
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({0}, {7})));
  x.a.accepting[2] = false;
  x.a.accepting[0] = true;  // accepting, but not on the cycle
  CHECK_FALSE(is_accepting_product_lasso(x.a, lasso({0}, {1, 2})));
}

TEST_CASE("the cycle searches stop at max_cycle_work", "[product_search]") {
  // A ring of accepting states: every search walks the whole ring.
  const std::uint32_t n = 100;
  std::vector<std::vector<std::uint32_t>> out(n);
  for (std::uint32_t p = 0; p < n; ++p) out[p] = {(p + 1) % n};
  Plain x = plain(out, std::vector<bool>(n, true), std::vector<bool>(n, false), {0});
  SearchOptions options;
  options.optimal = true;  // every goal's search
  options.max_cycle_work = 1000;
  try {
    (void)feedback_policy(x.a, x.d, x.sccs, options);
    FAIL("no SearchLimit");
  } catch (const SearchLimit& e) {
    CHECK_THAT(e.what(), Catch::Contains("max_cycle_work = 1000"));
  }
  options.max_cycle_work = n * n;
  const Policy policy = feedback_policy(x.a, x.d, x.sccs, options);
  CHECK(policy.cost[5] == n);
}

TEST_CASE("bad input gets a clear message", "[product_search]") {
  Plain x = plain({{1}, {0}}, {true, false}, {false, false}, {0});
  const auto message_of = [&](const Plain& y, const SearchOptions& options = {}) {
    try {
      (void)feedback_policy(y.a, y.d, y.sccs, options);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  Plain negative = x;
  negative.d.edge_cost = {1, -2};
  CHECK_THAT(message_of(negative), Catch::Contains("edge_cost[1]"));
  Plain short_costs = x;
  short_costs.d.edge_cost = {1};
  CHECK_THAT(message_of(short_costs), Catch::Contains("edge_cost has 1 entries"));
  Plain wrong_sccs = x;
  wrong_sccs.sccs.component = {0};
  CHECK_THAT(message_of(wrong_sccs), Catch::Contains("Sccs"));
  Plain no_system_edge = x;
  no_system_edge.d.graph = csr({{1}, {}});
  no_system_edge.d.edge_cost = {1};
  CHECK_THAT(message_of(no_system_edge), Catch::Contains("no system edge 1 -> 0"));
  Plain into_start = x;
  into_start.a.system[0] = kStart;
  CHECK_THAT(message_of(into_start), Catch::Contains("enters the Start state 0"));
  // Three states 0 → 1, 1 → 0, 2 → 1 written with offsets that go back (0, 2, 1, 3): the
  // ends still match, so only the monotonicity check catches it.
  Plain decreasing = plain({{1}, {0}, {1}}, {true, false, false}, {false, false, false}, {0});
  decreasing.a.graph.offsets = {0, 2, 1, 3};
  CHECK_THAT(message_of(decreasing), Catch::Contains("offsets decrease at state 1"));
  Plain from_one = x;
  from_one.a.graph.offsets.front() = 1;
  CHECK_THAT(message_of(from_one), Catch::Contains("offsets do not run from 0"));
  CHECK_THAT(
      [&] {
        try {
          (void)tlmp::automata::halting_policy(decreasing.a, decreasing.d);
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string("no exception");
      }(),
      Catch::Contains("offsets decrease at state 1"));
  SearchOptions bad_beta;
  bad_beta.beta = -1;
  CHECK_THAT(message_of(x, bad_beta), Catch::Contains("beta"));
  const Policy policy = feedback_policy(x.a, x.d, x.sccs);
  CHECK_THROWS_WITH(best_lasso(x.a, x.d, policy, {}, id(9)), Catch::Contains("from state 9 of 2"));
  Policy short_policy = policy;
  short_policy.cost.pop_back();
  CHECK_THROWS_WITH(best_lasso(x.a, x.d, short_policy), Catch::Contains("Policy"));
  // best_lasso checks the states it walks, and the whole product before a cycle search.
  Plain bad_state = x;
  bad_state.a.system[1] = 7;
  CHECK_THROWS_WITH(best_lasso(bad_state.a, bad_state.d, policy),
                    Catch::Contains("has system state 7"));
  CHECK_THROWS_WITH(best_lasso(into_start.a, into_start.d, policy),
                    Catch::Contains("enters the Start state 0"));
}

TEST_CASE("end to end: plans satisfy their formulas", "[product_search]") {
  using tlmp::logic::parse_formula_or_throw;
  SECTION("G F a & G F b on a ring: the plan goes round") {
    Lts d = ring(6);
    d.labels[1] = {"a"};
    d.labels[4] = {"b"};
    const auto f = parse_formula_or_throw("G F a & G F b");
    const Plan p = plan(d, f);
    REQUIRE(p.lasso);
    CHECK_FALSE(p.lasso->halts);
    CHECK(is_accepting_product_lasso(p.a, *p.lasso));
    CHECK(tlmp::logic::evaluate(f, word_of(d, p.a, *p.lasso)));
    // Visiting 1 and 4 alternately takes 6 steps per round; the cycle's states number 6 too.
    CHECK(p.lasso->cycle_cost == 6);
    CHECK(p.lasso->cycle.size() == 6u);
  }
  SECTION("F a & F b & F c & F d on a grid: the plan visits the corners and halts") {
    Lts d = grid(4, 4);
    d.labels[0] = {"a"};
    d.labels[3] = {"b"};
    d.labels[15] = {"c"};
    d.labels[12] = {"d"};
    const auto f = parse_formula_or_throw("F a & F b & F c & F d");
    const Plan p = plan(d, f);
    REQUIRE(p.lasso);
    CHECK(p.lasso->halts);
    CHECK(is_accepting_product_lasso(p.a, *p.lasso));
    CHECK(tlmp::logic::evaluate(f, word_of(d, p.a, *p.lasso)));
    // From corner a the three other corners are 3 + 3 + 3 steps apart; Start → q0 costs 0.
    CHECK(p.lasso->cost == 9);
    CHECK(p.lasso->prefix.size() == 10u);  // (Start, s0) and 9 states before the halting one
    CHECK(p.a.system[p.lasso->prefix.front().index()] == kStart);
  }
  SECTION("an unsatisfiable specification has no plan") {
    Lts d = ring(4);
    d.labels[2] = {"a"};
    const Plan p = plan(d, parse_formula_or_throw("F a & G !a"));
    CHECK_FALSE(p.lasso);
  }
}

TEST_CASE("end to end: random formulas on random systems", "[product_search]") {
  int planned = 0;
  int unplanned = 0;
  check_property(
      "a plan's word satisfies the formula; no plan means no short satisfying run", 300, [&] {
        const Lts d = random_lts(5, false);
        const auto f = random_plan_formula(10);
        const Plan p = plan(d, f);
        if (p.lasso) {
          ++planned;
          RC_ASSERT(is_accepting_product_lasso(p.a, *p.lasso));
          RC_ASSERT(tlmp::logic::evaluate(f, word_of(d, p.a, *p.lasso)));
        } else {
          ++unplanned;
          RC_ASSERT(!some_short_run_satisfies(d, f, 5));
        }
      });
  CHECK(planned > 50);
  CHECK(unplanned > 50);
}

TEST_CASE("the hops search walks a built product backwards without reversing it",
          "[product_search]") {
  // build_product records B's moves (Product::buchi_moves), and the breadth-first pass then
  // generates A's predecessors from D's and B's on pair keys; a copy of the product without
  // them makes the pass reverse A's graph instead. The two must give the same policy: values,
  // own goals and every tie.
  int compared = 0;
  int with_cycles = 0;
  // Half of the formulas are recurrences, whose accepting states need cycles (cycle goals).
  const std::vector<std::string> recurrences = {
      "G F a & G F b", "G F (a & !b) & G F b", "G (a -> F b) & G F a", "G F a & G !b",
      "G F a & F G !b", "G F !a & G F (a & b)"};
  check_property("pair predecessors = the reversed graph", 400, [&] {
    const Lts lts = random_lts(30, true, 1);
    const auto f = uniform(0, 2) == 0
                       ? random_plan_formula(12)
                       : tlmp::logic::parse_formula_or_throw(
                             recurrences[uniform<std::size_t>(0, recurrences.size())]);
    const auto b = tlmp::automata::translate(f);
    const LetteredSystem d = tlmp::automata::lettered_system(lts, b);
    const Product a = build_product(d, b);
    RC_ASSERT(a.buchi_moves.num_vertices() == d.letters.size() * b.num_states());
    Product by_graph = a;
    by_graph.buchi_moves = tlmp::automata::CsrGraph{};
    const Sccs sccs = tlmp::automata::strongly_connected_components(a.graph);
    SearchOptions options;
    options.beta = static_cast<double>(uniform(0, 3));
    const Policy implicit = feedback_policy(a, d, sccs, options);
    const Policy reversed = feedback_policy(by_graph, d, sccs, options);
    RC_ASSERT(implicit.cost == reversed.cost);
    RC_ASSERT(implicit.next == reversed.next);
    RC_ASSERT(implicit.own_cycle_cost == reversed.own_cycle_cost);
    ++compared;
    // Cycle goals: accepting states on a cycle, without the stutter loop.
    for (std::uint32_t p = 0; p < a.num_states(); ++p) {
      if (a.accepting[p] && !a.halting[p] && implicit.can_accept(id(p)) && a.system[p] != kStart) {
        ++with_cycles;
        break;
      }
    }
  });
  CHECK(compared == 400);
  CHECK(with_cycles > 40);
}

TEST_CASE("the policy is the same on any number of threads", "[product_search]") {
  // The cycle searches are shared out among SearchOptions::threads threads; each goal's search
  // is independent, so values, own cycles and every tie must be those of one thread — with unit
  // costs (A* on buckets) and with real costs (A* on a heap).
  int compared = 0;
  int many_cycle_goals = 0;
  const std::vector<std::string> recurrences = {
      "G F a & G F b", "G F (a & !b) & G F b", "G (a -> F b) & G F a", "G F a & F G !b",
      "G F !a & G F (a & b)"};
  check_property("threads 1 = threads 2, 3, 8", 150, [&] {
    const Lts lts = random_lts(60, true, 1);
    const auto f = tlmp::logic::parse_formula_or_throw(
        recurrences[uniform<std::size_t>(0, recurrences.size())]);
    const auto b = tlmp::automata::translate(f);
    LetteredSystem d = tlmp::automata::lettered_system(lts, b);
    if (uniform(0, 2) == 0) {
      for (std::size_t e = 0; e < d.graph.num_edges(); ++e) {
        d.edge_cost.push_back(uniform(1, 10000) / 1000.0);
      }
    }
    const Product a = build_product(d, b);
    const Sccs sccs = tlmp::automata::strongly_connected_components(a.graph);
    SearchOptions options;
    options.beta = static_cast<double>(uniform(0, 3));
    options.optimal = uniform(0, 2) == 0;
    options.threads = 1;
    const Policy one = feedback_policy(a, d, sccs, options);
    for (const unsigned threads : {2u, 3u, 8u}) {
      options.threads = threads;
      const Policy shared = feedback_policy(a, d, sccs, options);
      RC_ASSERT(shared.cost == one.cost);
      RC_ASSERT(shared.next == one.next);
      RC_ASSERT(shared.own_cycle_cost == one.own_cycle_cost);
      RC_ASSERT(shared.cycle_work == one.cycle_work);
    }
    ++compared;
    std::size_t cycle_goals = 0;
    for (std::uint32_t p = 0; p < a.num_states(); ++p) {
      cycle_goals += a.accepting[p] && !a.halting[p] && a.system[p] != kStart &&
                     !sccs.trivial[sccs.component[p]];
    }
    RC_ASSERT((one.cycle_work > 0) == (cycle_goals > 0));
    if (cycle_goals >= 4) ++many_cycle_goals;
  });
  CHECK(compared == 150);
  CHECK(many_cycle_goals > 30);
}

TEST_CASE("the cycle searches' work limit does not depend on the threads", "[product_search]") {
  // The ring of "stop at max_cycle_work": 100 searches of 100 relaxations each, 10^4 in all.
  const std::uint32_t n = 100;
  std::vector<std::vector<std::uint32_t>> out(n);
  for (std::uint32_t p = 0; p < n; ++p) out[p] = {(p + 1) % n};
  Plain x = plain(out, std::vector<bool>(n, true), std::vector<bool>(n, false), {0});
  for (const unsigned threads : {1u, 2u, 4u}) {
    CAPTURE(threads);
    SearchOptions options;
    options.optimal = true;  // every goal's search
    options.threads = threads;
    options.max_cycle_work = n * n - 1;
    CHECK_THROWS_AS(feedback_policy(x.a, x.d, x.sccs, options), SearchLimit);
    options.max_cycle_work = n * n;
    const Policy policy = feedback_policy(x.a, x.d, x.sccs, options);
    CHECK(policy.cycle_work == n * n);
    for (std::uint32_t p = 0; p < n; ++p) {
      CHECK(policy.own_cycle_cost[p] == n);
      CHECK(policy.next[p] == id((p + 1) % n));
    }
  }
}
