#include "goal_selection.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <numeric>
#include <queue>
#include <utility>
#include <vector>

#include "common.hpp"
#include "cycle_search.hpp"

namespace tlmp::automata::search_detail {

namespace {

/// Candidates are searched in batches of this many (shared among the threads); a fixed size
/// keeps the selection, and so the policy, independent of the number of threads.
constexpr std::size_t kCandidateBatch = 8;

/// The cost from the best initial state (a prefix's cost, product_search.hpp's objective) of
/// every state closer than the best lasso through a goal with a value, and that best lasso's
/// cost: Dijkstra (breadth-first for unit costs with free Start edges) from the initial states,
/// which takes each valued goal's lasso as it settles it and stops once no closer state is
/// left: a goal further away than the best lasso cannot give a cheaper one. The states not
/// reached keep +infinity.
struct FromInitial {
  std::vector<double> distance;
  double best_lasso = kInfinity;
};

FromInitial distances_from_initial(const Product& a, const EdgeCosts& costs, const Policy& policy) {
  FromInitial out;
  std::vector<double>& dist = out.distance;
  dist.assign(a.num_states(), kInfinity);
  const auto settle = [&](std::uint32_t u) {
    if (policy.own_cycle_cost[u] != kInfinity) {
      out.best_lasso = std::min(out.best_lasso, dist[u] + policy.cost[u]);
    }
  };
  bool free_start = costs.unit();
  for (const ProductStateId p0 : a.initial) {
    dist[p0.index()] = 0;
    if (is_start(a, p0.value())) {
      for (std::uint32_t v : a.graph.successors(p0.value())) {
        free_start = free_start && costs.start_edge(v) == 0;
      }
    }
  }
  if (free_start) {
    // Start states are queued first and their edges are free, so the queue stays in order of
    // distance: breadth-first gives the exact values.
    std::vector<std::uint32_t> queue;
    queue.reserve(a.num_states());
    for (const ProductStateId p0 : a.initial) queue.push_back(p0.value());
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t u = queue[head];
      if (dist[u] >= out.best_lasso) break;
      settle(u);
      for (std::uint32_t v : a.graph.successors(u)) {
        if (dist[v] != kInfinity) continue;
        dist[v] = dist[u] + (is_start(a, u) ? 0.0 : 1.0);
        queue.push_back(v);
      }
    }
    return out;
  }
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (const ProductStateId p0 : a.initial) heap.emplace(0, p0.value());
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d >= out.best_lasso) break;
    if (d > dist[u]) continue;
    settle(u);
    for (std::uint32_t v : a.graph.successors(u)) {
      const double nd = d + costs.edge(u, v);
      if (nd < dist[v]) {
        dist[v] = nd;
        heap.emplace(nd, v);
      }
    }
  }
  return out;
}

/// Per cycle goal: a lower bound on its cycle's cost — a cycle leaves g and must reach a cycle
/// goal again, so it costs at least min over g's successors v of edge + distance from v to the
/// nearest cycle goal — and the goal that bound leads to (its "nearest next accepting state").
struct NextGoal {
  double bound;
  std::uint32_t goal;
};

NextGoal next_goal(const Product& a, const EdgeCosts& costs, const std::vector<GoalBound>& bounds,
                   const std::vector<std::uint32_t>& nearest, std::uint32_t g) {
  NextGoal best{kInfinity, kNone};
  for (std::uint32_t v : a.graph.successors(g)) {
    if (bounds[v].distance == kInfinity) continue;
    const double c = costs.system_edge(g, v) + bounds[v].distance;
    if (c < best.bound || (c == best.bound && nearest[v] < best.goal)) best = {c, nearest[v]};
  }
  return best;
}

/// One goal per loop of the map goal → its nearest next goal (the smallest id on the loop):
/// every cycle goal reaches a loop by that map, so once these goals have values every state
/// from which a cycle goal is reachable has a finite value in the backward pass.
std::vector<std::uint32_t> loop_goals(const std::vector<std::uint32_t>& cycle_goals,
                                      const std::vector<std::uint32_t>& successor) {
  constexpr std::uint32_t kUnseen = kNone;
  std::vector<std::uint32_t> walk_of(cycle_goals.size(), kUnseen);
  std::vector<std::uint32_t> loops;
  for (std::uint32_t start = 0; start < cycle_goals.size(); ++start) {
    std::uint32_t i = start;
    while (walk_of[i] == kUnseen) {
      walk_of[i] = start;
      i = successor[i];
    }
    if (walk_of[i] != start) continue;  // joined an earlier walk
    std::uint32_t smallest = cycle_goals[i];
    for (std::uint32_t j = successor[i]; j != i; j = successor[j]) {
      smallest = std::min(smallest, cycle_goals[j]);
    }
    loops.push_back(smallest);
  }
  std::sort(loops.begin(), loops.end());
  return loops;
}

}  // namespace

void find_selected_goal_cycles(const Product& a, const Sccs& sccs, const EdgeCosts& costs,
                               const std::vector<GoalBound>& bounds,
                               const std::vector<std::uint32_t>& nearest,
                               const std::vector<std::uint32_t>& cycle_goals,
                               const SearchOptions& options, WorkBudget& budget, Policy& policy) {
  const std::size_t n = a.num_states();
  std::vector<std::uint32_t> index_of(n, kNone);
  for (std::uint32_t i = 0; i < cycle_goals.size(); ++i) index_of[cycle_goals[i]] = i;
  std::vector<double> lower(cycle_goals.size());
  std::vector<std::uint32_t> successor(cycle_goals.size());
  for (std::uint32_t i = 0; i < cycle_goals.size(); ++i) {
    const NextGoal next = next_goal(a, costs, bounds, nearest, cycle_goals[i]);
    // A goal on a cycle always reaches a cycle goal again (itself, at least).
    lower[i] = next.bound;
    successor[i] = index_of[next.goal];
  }
  find_goal_cycles(a, sccs, costs, bounds, loop_goals(cycle_goals, successor), options, budget,
                   policy);

  // The best lasso from the initial states so far, over the goals with values.
  const FromInitial initial = distances_from_initial(a, costs, policy);
  const std::vector<double>& from_initial = initial.distance;
  double best = initial.best_lasso;
  // The candidates, by lower bound on a lasso through them (then by id).
  std::vector<double> key(cycle_goals.size());
  for (std::uint32_t i = 0; i < cycle_goals.size(); ++i) {
    key[i] = from_initial[cycle_goals[i]] + options.beta * lower[i];
  }
  std::vector<std::uint32_t> order(cycle_goals.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
    return key[x] < key[y] || (key[x] == key[y] && cycle_goals[x] < cycle_goals[y]);
  });
  std::size_t searched = 0;
  std::size_t next = 0;
  std::vector<std::uint32_t> batch;
  while (true) {
    batch.clear();
    for (; next < order.size() && key[order[next]] < best && batch.size() < kCandidateBatch &&
           searched + batch.size() < options.candidate_cycles;
         ++next) {
      const std::uint32_t g = cycle_goals[order[next]];
      if (policy.own_cycle_cost[g] == kInfinity) batch.push_back(g);
    }
    if (batch.empty()) break;
    find_goal_cycles(a, sccs, costs, bounds, batch, options, budget, policy);
    searched += batch.size();
    for (std::uint32_t g : batch) best = std::min(best, from_initial[g] + policy.cost[g]);
  }
  while (next < order.size() && policy.own_cycle_cost[cycle_goals[order[next]]] != kInfinity) ++next;
  policy.optimal_from_initial = next == order.size() || !(key[order[next]] < best);
}

}  // namespace tlmp::automata::search_detail
