#include "goal_distances.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tlmp/automata/graph.hpp"

#include "../graph_detail.hpp"
#include "queues.hpp"

namespace tlmp::automata::search_detail {

namespace {

/// Multi-source backward Dijkstra from the goals, on entry cost[g] = V(g), next[g] = g's own
/// step and own_cycle_cost[g] finite for the goals (`goals` sorted by (V, id)). A goal keeps
/// its own value unless a path through another goal is strictly cheaper; among equally cheap
/// successors the smaller id wins. Start states are left to finish_start_states.
template <class Queue>
void backward_pass(const Product& a, const CsrGraph& predecessors, const EdgeCosts& costs,
                   const std::vector<std::uint32_t>& goals, Queue queue, Policy& policy) {
  const std::size_t n = a.num_states();
  // Per-state flags as bits, which stay in cache where the per-state doubles do not. Start
  // states count as settled from the outset, so that one bit test per edge skips them too.
  std::vector<bool> settled(n, false);
  std::vector<bool> own(n, false);
  for (std::uint32_t p = 0; p < n; ++p) {
    settled[p] = is_start(a, p);
    own[p] = policy.own_cycle_cost[p] != kInfinity;
  }
  std::size_t next_goal = 0;
  while (next_goal < goals.size() || !queue.empty()) {
    std::uint32_t u;
    if (next_goal < goals.size() &&
        (queue.empty() || policy.cost[goals[next_goal]] <= queue.min_key())) {
      u = goals[next_goal++];
      // A goal whose own value was beaten was queued with its better cost.
      if (settled[u] || !own[u]) continue;
      queue.advance(policy.cost[u]);
    } else {
      const auto [key, v] = queue.pop();
      if (settled[v] || key != policy.cost[v]) continue;
      u = v;
    }
    settled[u] = true;
    const double du = policy.cost[u];
    for (std::uint32_t v : predecessors.successors(u)) {
      if (settled[v]) continue;
      const double nd = du + costs.system_edge(v, u);
      if (nd < policy.cost[v]) {
        policy.cost[v] = nd;
        policy.next[v] = ProductStateId(u);
        own[v] = false;
        queue.push(nd, v);
      } else if (nd == policy.cost[v] && !own[v] && u < policy.next[v].value()) {
        policy.next[v] = ProductStateId(u);
      }
    }
  }
  for (std::uint32_t g : goals) {
    if (!own[g]) policy.own_cycle_cost[g] = kInfinity;
  }
}

/// backward_pass for unit edge costs and integral goal values (the hops model), in two passes.
///
/// Levels: breadth-first on the predecessors, level by level: the goals of value L join the
/// queue when level L starts, and the states of level L give their predecessors without a
/// smaller value the value L + 1. With unit costs a state's first value below its own is final,
/// so each state is queued at most once and no settled flag or stale queue entry is needed.
/// Values are 32-bit integers (`fits_levels`), half the bytes of the doubles: the pass is bound
/// by its random reads of them, and it writes nothing else.
///
/// Successors: then, in id order on the forward edges, each state takes the smallest-id
/// successor one level below it, and a goal whose level is still its own value keeps its own
/// step. These are backward_pass's values and ties (the smaller id among equally cheap
/// successors; a goal keeps its own value unless a path through another goal is strictly
/// cheaper), and the pass reads A sequentially instead of writing successors and flags at
/// random during the search.
constexpr std::uint32_t kNoLevel = ~std::uint32_t{0};

bool fits_levels(const Product& a, const std::vector<std::uint32_t>& goals, const Policy& policy) {
  const double most = goals.empty() ? 0 : policy.cost[goals.back()];
  return most + static_cast<double>(a.num_states()) < static_cast<double>(kNoLevel);
}

/// Breadth-first levels over a space of items (product state ids, or pair keys), level by
/// level: `level` holds kNoLevel for the items to value and something smaller for those never
/// to be relaxed; goal i (items `goals`, in the pass's order) has value goal_level[i] and joins
/// the queue when its level starts, unless a smaller value beat it.
/// `predecessors.for_each(u, f)` calls f(v) for each predecessor v of u.
template <class Predecessors>
void breadth_first_levels(const Predecessors& predecessors, const std::vector<std::uint32_t>& goals,
                          const std::vector<std::uint32_t>& goal_level,
                          std::vector<std::uint32_t>& level) {
  for (std::size_t i = 0; i < goals.size(); ++i) level[goals[i]] = goal_level[i];
  std::vector<std::uint32_t> queue;
  queue.reserve(level.size());
  std::size_t head = 0;
  std::size_t next_goal = 0;
  std::uint32_t current = goals.empty() ? 0 : goal_level.front();
  while (head < queue.size() || next_goal < goals.size()) {
    if (head == queue.size()) current = std::max(current, goal_level[next_goal]);
    for (; next_goal < goals.size() && goal_level[next_goal] <= current; ++next_goal) {
      // A goal whose own value was beaten was queued with its better value.
      if (level[goals[next_goal]] == goal_level[next_goal]) queue.push_back(goals[next_goal]);
    }
    const std::size_t level_end = queue.size();
    const std::uint32_t offered = current + 1;
    for (; head < level_end; ++head) {
      predecessors.for_each(queue[head], [&](std::uint32_t v) {
        if (offered < level[v]) {
          level[v] = offered;
          queue.push_back(v);
        }
      });
    }
    current = offered;
  }
}

std::vector<std::uint32_t> goal_levels(const std::vector<std::uint32_t>& goals, const Policy& policy) {
  std::vector<std::uint32_t> goal_level(goals.size());
  for (std::size_t i = 0; i < goals.size(); ++i) {
    goal_level[i] = static_cast<std::uint32_t>(policy.cost[goals[i]]);
  }
  return goal_level;
}

/// A's predecessors on product state ids, from the reversed graph.
struct ReversedGraph {
  const CsrGraph& predecessors;

  template <class F>
  void for_each(std::uint32_t u, F&& f) const {
    for (const std::uint32_t v : predecessors.successors(u)) f(v);
  }
};

/// The levels by product state (kNoLevel: acceptance impossible), on the reversed graph of A.
/// Start states get 0, below any value offered, so that they are never relaxed;
/// finish_start_states values them.
std::vector<std::uint32_t> levels_on_reversed_graph(const Product& a, const CsrGraph& predecessors,
                                                    const std::vector<std::uint32_t>& goals,
                                                    const Policy& policy) {
  std::vector<std::uint32_t> level(a.num_states(), kNoLevel);
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    if (is_start(a, p)) level[p] = 0;
  }
  breadth_first_levels(ReversedGraph{predecessors}, goals, goal_levels(goals, policy), level);
  return level;
}

/// A's predecessors without a reversed copy of its graph, on pair keys (PairIndex): those of
/// (q', s') are the reachable pairs (q, s) with q → q' in D and s → s' on h(q') (Def. 5), from
/// D's predecessors (a reversed copy of D, |S| times smaller than A's) and B's per letter
/// (Product::buchi_moves). Start states are no pair, so they are never generated: nothing
/// enters Start.
class PairPredecessors {
 public:
  /// Only for a product that records its pairs and B's moves for `d`'s letters (build_product).
  static bool applies(const Product& a, const LetteredSystem& d) {
    const PairIndex& pairs = a.pairs;
    if (pairs.shift >= 32 || (std::uint64_t{1} << pairs.shift) < a.buchi_states) return false;
    const std::uint64_t keys = std::uint64_t{a.system_states} << pairs.shift;
    const auto words = static_cast<std::size_t>((keys + 63) / 64);
    return keys <= (std::uint64_t{1} << 32) && pairs.bits.size() == words &&
           pairs.first_id.size() == words &&
           a.buchi_moves.num_vertices() == d.letters.size() * a.buchi_states &&
           a.buchi_moves.offsets.front() == 0 &&
           a.buchi_moves.offsets.back() == a.buchi_moves.num_edges() &&
           std::ranges::all_of(a.buchi_moves.targets,
                               [&](std::uint32_t s2) { return s2 < a.buchi_states; }) &&
           d.letter.size() == a.system_states &&
           std::ranges::all_of(d.letter, [&](std::uint32_t l) { return l < d.letters.size(); });
  }

  PairPredecessors(const Product& a, const LetteredSystem& d)
      : pairs_(a.pairs),
        letter_(d.letter),
        system_predecessors_(reversed(d.graph)),
        buchi_predecessors_(predecessors_per_letter(a.buchi_moves, a.buchi_states)),
        num_buchi_(static_cast<std::uint32_t>(a.buchi_states)) {}

  template <class F>
  void for_each(std::uint32_t key, F&& f) const {
    const unsigned shift = pairs_.shift;
    const std::uint32_t q2 = key >> shift;
    const std::uint32_t s2 = key & ((std::uint32_t{1} << shift) - 1);
    const std::uint32_t letter_base = letter_[q2] * num_buchi_;
    for (const std::uint32_t from_row : buchi_predecessors_.successors(letter_base + s2)) {
      const std::uint32_t s = from_row - letter_base;
      for (const std::uint32_t q : system_predecessors_.successors(q2)) {
        const std::uint32_t k = (q << shift) | s;
        if (pairs_.contains(k)) f(k);
      }
    }
  }

 private:
  /// B's moves reversed letter by letter: row letter · |S| + s' lists the rows letter · |S| + s
  /// with s → s' on that letter.
  static CsrGraph predecessors_per_letter(const CsrGraph& moves, std::size_t buchi_states) {
    CsrGraph rows;  // moves as a graph on the rows: letter · |S| + s → letter · |S| + s'
    rows.offsets = moves.offsets;
    rows.targets.reserve(moves.num_edges());
    for (std::uint32_t row = 0; row < moves.num_vertices(); ++row) {
      const auto letter_base = static_cast<std::uint32_t>(row / buchi_states * buchi_states);
      for (const std::uint32_t s2 : moves.successors(row)) rows.targets.push_back(letter_base + s2);
    }
    return detail::reversed_unchecked(rows);
  }

  const PairIndex& pairs_;
  const std::vector<std::uint32_t>& letter_;
  const CsrGraph system_predecessors_;
  const CsrGraph buchi_predecessors_;
  const std::uint32_t num_buchi_;
};

/// levels_on_reversed_graph's result by PairPredecessors: the pass runs on pair keys, so that
/// it reads at random only the level array (no reversed graph to build and read, no id to
/// compute per edge), and the levels are then listed in id order (ids are ranks of keys).
std::vector<std::uint32_t> levels_on_pairs(const Product& a, const LetteredSystem& d,
                                           const std::vector<std::uint32_t>& goals,
                                           const Policy& policy) {
  const PairIndex& pairs = a.pairs;
  std::vector<std::uint32_t> level_of_key(
      static_cast<std::size_t>(std::uint64_t{a.system_states} << pairs.shift), kNoLevel);
  std::vector<std::uint32_t> goal_keys(goals.size());
  for (std::size_t i = 0; i < goals.size(); ++i) {
    goal_keys[i] = static_cast<std::uint32_t>(
        PairIndex::key(a.system[goals[i]], a.buchi[goals[i]], pairs.shift));
  }
  breadth_first_levels(PairPredecessors(a, d), goal_keys, goal_levels(goals, policy), level_of_key);
  // Start states keep kNoLevel: they are no pair, and breadth_first_pass skips them.
  std::vector<std::uint32_t> level(a.num_states(), kNoLevel);
  for (std::size_t w = 0; w < pairs.bits.size(); ++w) {
    std::uint32_t p = pairs.first_id[w];
    for (std::uint64_t bits = pairs.bits[w]; bits != 0; bits &= bits - 1) {
      level[p++] = level_of_key[w * 64 + static_cast<unsigned>(std::countr_zero(bits))];
    }
  }
  return level;
}

void breadth_first_pass(const Product& a, const std::vector<std::uint32_t>& level, Policy& policy) {
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    const std::uint32_t l = level[p];
    if (l == kNoLevel || is_start(a, p)) continue;
    if (policy.own_cycle_cost[p] != kInfinity) {
      if (static_cast<double>(l) == policy.cost[p]) continue;  // p keeps its own step
      policy.own_cycle_cost[p] = kInfinity;
    }
    // A select rather than a branch: whether a successor is one level below goes either way.
    std::uint32_t best = kNone;
    for (std::uint32_t w : a.graph.successors(p)) {
      best = std::min(best, level[w] == l - 1 ? w : kNone);
    }
    policy.next[p] = ProductStateId(best);
    policy.cost[p] = l;
  }
}

/// Start states have no predecessors: each takes its best successor after the pass.
void finish_start_states(const Product& a, const EdgeCosts& costs, Policy& policy) {
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    if (!is_start(a, p)) continue;
    policy.own_cycle_cost[p] = kInfinity;
    for (std::uint32_t p2 : a.graph.successors(p)) {
      if (policy.cost[p2] == kInfinity) continue;
      const double c = costs.start_edge(p2) + policy.cost[p2];
      if (c < policy.cost[p] || (c == policy.cost[p] && p2 < policy.next[p].value())) {
        policy.cost[p] = c;
        policy.next[p] = ProductStateId(p2);
      }
    }
  }
}

/// The goals in the order the pass consumes them: by value, then by id.
std::vector<std::uint32_t> goals_by_value(const Product& a, const Policy& policy) {
  std::vector<std::uint32_t> goals;
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    if (policy.own_cycle_cost[p] != kInfinity) goals.push_back(p);
  }
  const auto by_value = [&](std::uint32_t x, std::uint32_t y) {
    return policy.cost[x] < policy.cost[y];
  };
  // Coverage tasks have millions of halting goals of one value: then they are already sorted.
  if (!std::is_sorted(goals.begin(), goals.end(), by_value)) {
    std::stable_sort(goals.begin(), goals.end(), by_value);
  }
  return goals;
}

/// Dial's queue is exact when every key is an integer the ring can span.
bool bucket_queue_fits(const Product& a, const EdgeCosts& costs,
                       const std::vector<std::uint32_t>& goals, const Policy& policy) {
  if (!costs.integral()) return false;
  double max_value = 0;
  for (std::uint32_t g : goals) {
    const double v = policy.cost[g];
    if (std::floor(v) != v) return false;
    max_value = std::max(max_value, v);
  }
  return max_value + costs.max_edge_cost() * static_cast<double>(a.num_states()) < kMaxExactInteger;
}

}  // namespace

void distances_to_goals(const Product& a, const LetteredSystem& d, const EdgeCosts& costs,
                        LazyPredecessors& predecessors, Policy& policy) {
  const std::vector<std::uint32_t> goals = goals_by_value(a, policy);
  if (costs.unit() && bucket_queue_fits(a, costs, goals, policy) && fits_levels(a, goals, policy)) {
    const std::vector<std::uint32_t> level =
        PairPredecessors::applies(a, d) ? levels_on_pairs(a, d, goals, policy)
                                        : levels_on_reversed_graph(a, predecessors.get(), goals, policy);
    breadth_first_pass(a, level, policy);
  } else if (bucket_queue_fits(a, costs, goals, policy)) {
    backward_pass(a, predecessors.get(), costs, goals, BucketQueue(costs.max_edge_cost()), policy);
  } else {
    backward_pass(a, predecessors.get(), costs, goals, HeapQueue(), policy);
  }
  finish_start_states(a, costs, policy);
}

}  // namespace tlmp::automata::search_detail
