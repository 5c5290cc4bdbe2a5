#pragma once
// Shared by the planning tests: small worlds built straight from triangles (no CGAL), and the
// independent oracles the Planner is compared with —
//  * the product D' × B written out from Def. 5 and the sound stutter rule (explicit pairs,
//    guards evaluated directly), with optimal lasso costs by plain Dijkstra: the optimum is the
//    minimum over goals g of dist(start, g) + β · (shortest cycle through g, or g's halt cost);
//  * a brute-force enumeration of the FTS's lassos up to a length bound, judged by the
//    semantics oracle logic::evaluate (no automaton involved);
//  * the label word of a plan, and a check that a plan is a run of B step by step.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/semantics.hpp"
#include "tlmp/planning/plan.hpp"

namespace planning_test {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace lg = tlmp::logic;
namespace pl = tlmp::planning;

using Names = std::set<std::string>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Worlds

/// A W × H grid of unit squares, each cut into two counter-clockwise triangles along its
/// diagonal: triangle 2·(j·W + i) is (i,j),(i+1,j),(i+1,j+1), triangle 2·(j·W + i) + 1 is
/// (i,j),(i+1,j+1),(i,j+1). `labels[k]` is triangle k's set of regions (names among
/// `regions`); `removed[k]` drops triangle k (a hole), renumbering the others in order.
struct GridSpec {
  int width = 1, height = 1;
  std::vector<std::string> regions = {"a", "b", "c"};
  std::vector<Names> labels;  ///< one per triangle of the full grid (missing: empty)
  std::vector<bool> removed;
};

inline ab::Triangulation grid_world(const GridSpec& g) {
  std::vector<ab::Point> vertices;
  for (int j = 0; j <= g.height; ++j) {
    for (int i = 0; i <= g.width; ++i) vertices.emplace_back(i, j);
  }
  auto v = [&](int i, int j) { return static_cast<std::uint32_t>(j * (g.width + 1) + i); };
  std::vector<std::array<std::uint32_t, 3>> corners;
  std::vector<Names> labels;
  for (int j = 0; j < g.height; ++j) {
    for (int i = 0; i < g.width; ++i) {
      const std::size_t k = 2 * static_cast<std::size_t>(j * g.width + i);
      const std::array<std::array<std::uint32_t, 3>, 2> two = {
          std::array<std::uint32_t, 3>{v(i, j), v(i + 1, j), v(i + 1, j + 1)},
          std::array<std::uint32_t, 3>{v(i, j), v(i + 1, j + 1), v(i, j + 1)}};
      for (std::size_t h = 0; h < 2; ++h) {
        if (k + h < g.removed.size() && g.removed[k + h]) continue;
        corners.push_back(two[h]);
        labels.push_back(k + h < g.labels.size() ? g.labels[k + h] : Names{});
      }
    }
  }
  // Label sets: the empty set first, then the distinct sets in order of appearance.
  std::vector<std::vector<std::uint32_t>> label_sets = {{}};
  bool disjoint = true;
  std::vector<std::uint32_t> label_of;
  for (const Names& names : labels) {
    std::vector<std::uint32_t> set;
    for (const std::string& n : names) {
      const auto it = std::find(g.regions.begin(), g.regions.end(), n);
      set.push_back(static_cast<std::uint32_t>(it - g.regions.begin()));
    }
    std::sort(set.begin(), set.end());
    if (set.size() > 1) disjoint = false;
    auto it = std::find(label_sets.begin(), label_sets.end(), set);
    if (it == label_sets.end()) it = label_sets.insert(label_sets.end(), set);
    label_of.push_back(static_cast<std::uint32_t>(it - label_sets.begin()));
  }
  std::vector<ab::Triangle> triangles(corners.size());
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::pair<std::size_t, int>>> edges;
  for (std::size_t q = 0; q < corners.size(); ++q) {
    triangles[q].vertex = corners[q];
    triangles[q].label = label_of[q];
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = corners[q][(k + 1) % 3], b = corners[q][(k + 2) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back({q, k});
      triangles[q].edge_kind[k] = ab::EdgeKind::Boundary;
    }
  }
  for (const auto& [key, sides] : edges) {
    if (sides.size() != 2) continue;
    const auto [q1, k1] = sides[0];
    const auto [q2, k2] = sides[1];
    triangles[q1].neighbour[k1] = ab::TriangleId(static_cast<std::uint32_t>(q2));
    triangles[q2].neighbour[k2] = ab::TriangleId(static_cast<std::uint32_t>(q1));
    triangles[q1].edge_kind[k1] = triangles[q2].edge_kind[k2] = ab::EdgeKind::Interior;
  }
  return ab::Triangulation(vertices, triangles, g.regions, label_sets, disjoint);
}

inline Names label_of(const ab::Triangulation& t, ab::TriangleId q) {
  const auto names = t.label_names(q);
  return Names(names.begin(), names.end());
}

inline ab::Point centroid(const ab::Triangulation& t, std::size_t q) {
  const auto& tri = t.triangles()[q];
  return (t.vertices()[tri.vertex[0]] + t.vertices()[tri.vertex[1]] + t.vertices()[tri.vertex[2]]) / 3;
}

inline ab::Point midpoint(const ab::Triangulation& t, std::size_t q, int k) {
  const auto& tri = t.triangles()[q];
  return (t.vertices()[tri.vertex[(k + 1) % 3]] + t.vertices()[tri.vertex[(k + 2) % 3]]) / 2;
}

/// The neighbours of q found from shared vertex pairs (not from Triangle::neighbour).
inline std::vector<std::pair<std::size_t, int>> neighbours(const ab::Triangulation& t, std::size_t q) {
  std::vector<std::pair<std::size_t, int>> result;  // (q', edge of q)
  const auto& a = t.triangles()[q].vertex;
  for (std::size_t r = 0; r < t.num_triangles(); ++r) {
    if (r == q) continue;
    const auto& b = t.triangles()[r].vertex;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = a[(k + 1) % 3], w = a[(k + 2) % 3];
      if (std::count(b.begin(), b.end(), u) && std::count(b.begin(), b.end(), w)) result.push_back({r, k});
    }
  }
  return result;
}

// ---------------------------------------------------------------------------------------------
// Automaton helpers

inline au::Valuation valuation(const au::Buchi& b, const Names& names) {
  au::Valuation v = 0;
  for (const auto& n : names) {
    if (auto i = b.proposition_index(n)) v |= au::Valuation{1} << *i;
  }
  return v;
}

/// Whether B accepts letter^ω from each state: a reachable accepting state on a cycle of the
/// letter's edges (transitive closure by repeated search; B is small).
inline std::vector<bool> accepts_forever_oracle(const au::Buchi& b, au::Valuation letter) {
  const std::size_t n = b.num_states();
  auto reach = [&](std::size_t from) {  // states reachable in ≥ 1 step
    std::vector<bool> seen(n, false);
    std::vector<std::size_t> stack = {from};
    while (!stack.empty()) {
      const std::size_t s = stack.back();
      stack.pop_back();
      for (const auto& e : b.out(au::StateId(static_cast<std::uint32_t>(s)))) {
        if (e.guard.matches(letter) && !seen[e.to.index()]) {
          seen[e.to.index()] = true;
          stack.push_back(e.to.index());
        }
      }
    }
    return seen;
  };
  std::vector<std::vector<bool>> r(n);
  for (std::size_t s = 0; s < n; ++s) r[s] = reach(s);
  std::vector<bool> result(n, false);
  for (std::size_t s = 0; s < n; ++s) {
    for (std::size_t f = 0; f < n; ++f) {
      const bool accepting = b.is_accepting(au::StateId(static_cast<std::uint32_t>(f)));
      if (accepting && r[f][f] && (f == s || r[s][f])) result[s] = true;
    }
  }
  return result;
}

inline bool has_edge(const au::Buchi& b, std::size_t s, std::size_t s2, au::Valuation letter) {
  for (const auto& e : b.out(au::StateId(static_cast<std::uint32_t>(s)))) {
    if (e.to.index() == s2 && e.guard.matches(letter)) return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Systems and the explicit product

/// A weighted labelled system: the hops FTS or the crossing system of the length model,
/// rebuilt from the geometry here.
struct System {
  std::vector<std::vector<std::pair<std::size_t, double>>> succ;
  std::vector<Names> label;
  std::vector<double> halt;
  std::vector<std::size_t> triangle;
  std::size_t initial = 0;
};

inline System hops_system(const ab::Triangulation& t, std::size_t q0) {
  System s;
  for (std::size_t q = 0; q < t.num_triangles(); ++q) {
    s.succ.emplace_back();
    for (auto [r, k] : neighbours(t, q)) s.succ.back().push_back({r, 1.0});
    s.label.push_back(label_of(t, ab::TriangleId(static_cast<std::uint32_t>(q))));
    s.halt.push_back(0);
    s.triangle.push_back(q);
  }
  s.initial = q0;
  return s;
}

/// States 4q + e: in q, entered by edge e (e < 3) or at the start point x (e = 3, only q0).
inline System length_system(const ab::Triangulation& t, std::size_t q0, const ab::Point& x) {
  System s;
  const std::size_t n = t.num_triangles();
  s.succ.resize(4 * n);
  s.label.resize(4 * n);
  s.halt.assign(4 * n, 0);
  s.triangle.resize(4 * n);
  for (std::size_t q = 0; q < n; ++q) {
    const auto near = neighbours(t, q);
    for (int e = 0; e < 4; ++e) {
      const std::size_t id = 4 * q + static_cast<std::size_t>(e);
      s.label[id] = label_of(t, ab::TriangleId(static_cast<std::uint32_t>(q)));
      s.triangle[id] = q;
      if (e == 3 && q != q0) continue;
      const ab::Point entry = e == 3 ? x : midpoint(t, q, e);
      s.halt[id] = (entry - centroid(t, q)).norm();
      for (auto [r, k] : near) {
        int back = -1;
        for (auto [r2, k2] : neighbours(t, r)) {
          if (r2 == q) back = k2;
        }
        s.succ[id].push_back({4 * r + static_cast<std::size_t>(back), (entry - midpoint(t, q, k)).norm()});
      }
    }
  }
  s.initial = 4 * q0 + 3;
  return s;
}

/// D' × B by Def. 5 with the sound stutter rule; state (σ, s) ↦ σ · |S| + s, Start excluded
/// (the initial states are given by their first step).
struct ExplicitProduct {
  const System* d = nullptr;
  std::size_t buchi_states = 0;
  std::vector<std::vector<std::pair<std::size_t, double>>> succ;
  std::vector<bool> accepting, halting;
  std::vector<double> halt_cost;
  std::vector<std::size_t> first;  ///< successors of (Start, s0) over all s0
  std::size_t id(std::size_t sigma, std::size_t s) const { return sigma * buchi_states + s; }
};

inline ExplicitProduct explicit_product(const System& d, const au::Buchi& b) {
  ExplicitProduct p;
  p.d = &d;
  p.buchi_states = b.num_states();
  const std::size_t n = d.succ.size() * b.num_states();
  p.succ.resize(n);
  p.accepting.resize(n);
  p.halting.resize(n);
  p.halt_cost.resize(n);
  std::map<Names, std::vector<bool>> forever;
  for (std::size_t sigma = 0; sigma < d.succ.size(); ++sigma) {
    const au::Valuation here = valuation(b, d.label[sigma]);
    auto it = forever.find(d.label[sigma]);
    if (it == forever.end()) it = forever.emplace(d.label[sigma], accepts_forever_oracle(b, here)).first;
    for (std::size_t s = 0; s < b.num_states(); ++s) {
      const std::size_t me = p.id(sigma, s);
      p.accepting[me] = b.is_accepting(au::StateId(static_cast<std::uint32_t>(s)));
      p.halting[me] = it->second[s];
      p.halt_cost[me] = d.halt[sigma];
      for (auto [sigma2, cost] : d.succ[sigma]) {
        const au::Valuation there = valuation(b, d.label[sigma2]);
        for (std::size_t s2 = 0; s2 < b.num_states(); ++s2) {
          if (has_edge(b, s, s2, there)) p.succ[me].push_back({p.id(sigma2, s2), cost});
        }
      }
    }
  }
  const au::Valuation start = valuation(b, d.label[d.initial]);
  for (auto s0 : b.initial_states()) {
    for (std::size_t s2 = 0; s2 < b.num_states(); ++s2) {
      if (has_edge(b, s0.index(), s2, start)) p.first.push_back(p.id(d.initial, s2));
    }
  }
  return p;
}

/// Shortest distances from sources given with their starting distances.
inline std::vector<double> dijkstra(const ExplicitProduct& p,
                                    const std::vector<std::pair<std::size_t, double>>& sources) {
  std::vector<double> dist(p.succ.size(), kInf);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (auto [s, d0] : sources) {
    if (d0 < dist[s]) {
      dist[s] = d0;
      queue.push({d0, s});
    }
  }
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[u]) continue;
    for (auto [v, c] : p.succ[u]) {
      if (d + c < dist[v]) {
        dist[v] = d + c;
        queue.push({dist[v], v});
      }
    }
  }
  return dist;
}

/// The optimal lasso cost from `sources` (prefix + β · cycle); +∞ when there is none. As
/// product_search.hpp defines the objective, a halting goal always halts (its cycle is the
/// stutter loop, even when a cycle through it would be cheaper); other accepting states
/// close their shortest cycle.
inline double optimal_cost(const ExplicitProduct& p, const std::vector<std::size_t>& sources, double beta) {
  std::vector<std::pair<std::size_t, double>> from;
  for (std::size_t s : sources) from.push_back({s, 0.0});
  const std::vector<double> dist = dijkstra(p, from);
  double best = kInf;
  for (std::size_t g = 0; g < p.succ.size(); ++g) {
    if (dist[g] == kInf) continue;
    if (p.halting[g]) {
      best = std::min(best, dist[g] + beta * p.halt_cost[g]);
    } else if (p.accepting[g] && !p.succ[g].empty()) {
      // Shortest cycle through g: one step out (its cost as the start distance), back to g.
      const double cycle = dijkstra(p, p.succ[g])[g];
      if (cycle < kInf) best = std::min(best, dist[g] + beta * cycle);
    }
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// Plans

/// The word the robot produces by following the plan: labels of the prefix, then of the cycle
/// forever (a halting plan's cycle is its last triangle).
inline lg::LassoWord plan_word(const ab::Triangulation& t, const pl::Plan& plan) {
  lg::LassoWord w;
  for (const auto& step : plan.prefix) {
    const Names n = label_of(t, step.triangle);
    w.prefix.emplace_back(n.begin(), n.end());
  }
  for (const auto& step : plan.cycle) {
    const Names n = label_of(t, step.triangle);
    w.cycle.emplace_back(n.begin(), n.end());
  }
  return w;
}

inline bool adjacent(const ab::Triangulation& t, ab::TriangleId a, ab::TriangleId b) {
  for (auto [r, k] : neighbours(t, a.index())) {
    if (r == b.index()) return true;
  }
  return false;
}

/// Whether the plan is a run of B along adjacent triangles from (q0 with some s0) — or, for a
/// replan, from (q0, s_start) — that is accepting (cycle with an accepting state) or halts in a
/// state from which B accepts the last label forever. Returns an explanation when it is not.
inline std::optional<std::string> invalid_run(const ab::Triangulation& t, const au::Buchi& b,
                                              const pl::Plan& plan, ab::TriangleId q0,
                                              std::optional<au::StateId> s_start = std::nullopt) {
  if (!plan.satisfiable) return "not satisfiable";
  if (plan.cycle.empty()) return "empty cycle";
  std::vector<pl::PlanStep> run = plan.prefix;
  if (plan.halts) {
    if (plan.cycle.size() != 1) return "a halting cycle has one step";
    if (run.empty() || run.back().triangle != plan.cycle[0].triangle || run.back().buchi != plan.cycle[0].buchi) {
      return "a halting plan ends its prefix in the halting state";
    }
  } else {
    run.insert(run.end(), plan.cycle.begin(), plan.cycle.end());
    run.push_back(plan.cycle.front());
  }
  if (run.front().triangle != q0) return "does not start in T(x0)";
  const au::Valuation first = valuation(b, label_of(t, q0));
  if (s_start) {
    if (run.front().buchi != *s_start) return "a replan starts in the given state";
  } else {
    bool ok = false;
    for (auto s0 : b.initial_states()) ok = ok || has_edge(b, s0.index(), run.front().buchi.index(), first);
    if (!ok) return "first Büchi state not reached from an initial state on h(T(x0))";
  }
  for (std::size_t i = 1; i < run.size(); ++i) {
    if (!adjacent(t, run[i - 1].triangle, run[i].triangle)) return "step " + std::to_string(i) + " is not a crossing";
    if (!has_edge(b, run[i - 1].buchi.index(), run[i].buchi.index(), valuation(b, label_of(t, run[i].triangle)))) {
      return "step " + std::to_string(i) + " is not a transition of B";
    }
  }
  if (plan.halts) {
    const auto& g = plan.cycle[0];
    if (!accepts_forever_oracle(b, valuation(b, label_of(t, g.triangle)))[g.buchi.index()]) {
      return "halts where B does not accept the label forever";
    }
    if ((g.point - centroid(t, g.triangle.index())).norm() > 1e-12) return "halts elsewhere than the centroid";
  } else {
    bool accepting = false;
    for (const auto& step : plan.cycle) accepting = accepting || b.is_accepting(step.buchi);
    if (!accepting) return "cycle without accepting state";
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Lassos of the FTS, judged by the semantics oracle

struct WalkOracle {
  bool satisfiable = false;
  double best = kInf;  ///< fewest crossings: k for a walk of k crossings that halts, k + 1 for a
                       ///< walk q0…qk closed by qk → qi
};

/// Every walk q0 … qk (k ≤ bound) of the FTS, as a halting lasso (qk forever) or closed by an
/// edge qk → qi into the cycle qi … qk, evaluated with logic::evaluate.
inline WalkOracle enumerate_lassos(const ab::Triangulation& t, std::size_t q0, lg::Formula phi, int bound) {
  WalkOracle result;
  std::vector<std::vector<std::size_t>> adj(t.num_triangles());
  std::vector<lg::Letter> letter(t.num_triangles());
  for (std::size_t q = 0; q < t.num_triangles(); ++q) {
    for (auto [r, k] : neighbours(t, q)) adj[q].push_back(r);
    const Names n = label_of(t, ab::TriangleId(static_cast<std::uint32_t>(q)));
    letter[q] = lg::Letter(n.begin(), n.end());
  }
  std::vector<std::size_t> walk = {q0};
  std::function<void()> visit = [&] {
    const std::size_t k = walk.size() - 1;
    if (static_cast<double>(k) >= result.best) return;  // every extension costs at least k
    lg::LassoWord halting;
    for (std::size_t q : walk) halting.prefix.push_back(letter[q]);
    halting.cycle = {letter[walk.back()]};
    if (static_cast<double>(k) < result.best && lg::evaluate(phi, halting)) {
      result.satisfiable = true;
      result.best = static_cast<double>(k);
    }
    for (std::size_t i = 0; i <= k; ++i) {
      if (static_cast<double>(k + 1) >= result.best) break;
      if (std::find(adj[walk.back()].begin(), adj[walk.back()].end(), walk[i]) == adj[walk.back()].end()) continue;
      lg::LassoWord w;
      for (std::size_t j = 0; j < i; ++j) w.prefix.push_back(letter[walk[j]]);
      for (std::size_t j = i; j <= k; ++j) w.cycle.push_back(letter[walk[j]]);
      if (lg::evaluate(phi, w)) {
        result.satisfiable = true;
        result.best = static_cast<double>(k + 1);
      }
    }
    if (static_cast<int>(k) >= bound) return;
    for (std::size_t r : adj[walk.back()]) {
      walk.push_back(r);
      visit();
      walk.pop_back();
    }
  };
  visit();
  return result;
}

inline double polyline(const std::vector<ab::Point>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

}  // namespace planning_test
