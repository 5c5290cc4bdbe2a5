#pragma once
/// \file
/// Private to the product search: shortest paths and cycles through one state (breadth-first,
/// Dijkstra, or A* towards the cycle goals), under the shared budget of edge relaxations
/// (SearchOptions::max_cycle_work).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"

#include "common.hpp"
#include "edge_costs.hpp"
#include "queues.hpp"

namespace tlmp::automata::search_detail {

/// The edge relaxations the cycle searches may spend (SearchOptions::max_cycle_work), shared by
/// the threads that run them. Only relaxations done are recorded, so whether the total exceeds
/// the limit does not depend on how the searches were shared out.
class WorkBudget {
 public:
  explicit WorkBudget(std::size_t limit) : limit_(limit) {}
  std::size_t limit() const { return limit_; }
  /// Records `work` more relaxations; false once the total exceeds the limit.
  bool spend(std::size_t work) {
    return spent_.fetch_add(work, std::memory_order_relaxed) + work <= limit_;
  }
  /// The relaxations recorded so far.
  std::size_t spent() const { return spent_.load(std::memory_order_relaxed); }

 private:
  const std::size_t limit_;
  std::atomic<std::size_t> spent_{0};
};

/// A search records its relaxations in the shared budget in batches of this many, so that
/// threads touch the shared counter rarely; the limit is overrun by less than a batch per
/// thread before a search stops.
inline constexpr std::size_t kWorkBatch = 4096;

/// Per state, for the A* cycle searches: a lower bound on its distance to any cycle goal (the
/// distance to the nearest one) and its SCC, side by side.
struct GoalBound {
  double distance;
  std::uint32_t component;
};

/// Shortest paths of at least one edge from a state to a target (a cycle when they are the
/// same state): breadth-first with unit costs, else Dijkstra, both stopping as soon as no
/// shorter path is possible. The dense scratch arrays are allocated once and reset only where a
/// search wrote, so a search costs what it explores, not |A|.
///
/// `sccs`, when given, prunes the search to the target's SCC (a cycle through g stays in it).
/// `bounds`, when given, hold for every state a lower bound on its distance to the target — the
/// distance to the nearest of all cycle goals, computed once (goal_bounds) — next to its SCC,
/// and the search is A*
/// on (distance + bound, id): with a consistent bound the first closing edge popped is optimal,
/// and the states explored are those on near-optimal routes instead of every state closer than
/// the cycle's length (on the benchmark grids 14 times fewer edge relaxations for
/// `G F a & G F b & G F c`). States the bound marks infinite cannot reach the target.
class PathSearch {
 public:
  PathSearch(const Product& a, const Sccs* sccs, const EdgeCosts& costs, WorkBudget& budget,
             const std::vector<GoalBound>* bounds = nullptr)
      : a_(a), sccs_(sccs), costs_(costs), budget_(budget), bounds_(bounds) {}

  /// The cost of a shortest path of at least one edge from `from` to `to` (+infinity when
  /// there is none).
  double run(std::uint32_t from, std::uint32_t to) {
    reset();
    if (dist_.empty()) {
      dist_.assign(a_.num_states(), kInfinity);
      parent_.assign(a_.num_states(), kNone);
    }
    from_ = from;
    to_ = to;
    closing_ = kNone;
    visit(from, 0, kNone);
    const double cost = bounds_ != nullptr ? a_star() : costs_.unit() ? breadth_first() : dijkstra();
    record_work();
    return cost;
  }

  /// The cost of the shortest cycle through g (g must be on a cycle).
  double cycle(std::uint32_t g) {
    const double cost = run(g, g);
    if (closing_ == kNone) {
      throw std::logic_error("product search: no cycle through accepting state " + str(g) +
                             " although its SCC is non-trivial (Sccs do not match the graph?)");
    }
    return cost;
  }

  /// After a cycle search from g: the state after g on the cycle (g itself for a self-loop).
  std::uint32_t first_step() const {
    std::uint32_t v = closing_;
    while (v != from_ && parent_[v] != from_) v = parent_[v];
    return v;
  }

  /// After a successful run: the path's states from `from` to the last one before `to`.
  std::vector<std::uint32_t> states() const {
    std::vector<std::uint32_t> path;
    for (std::uint32_t v = closing_; v != from_; v = parent_[v]) path.push_back(v);
    path.push_back(from_);
    std::reverse(path.begin(), path.end());
    return path;
  }

 private:
  void reset() {
    for (std::uint32_t v : touched_) {
      dist_[v] = kInfinity;
      parent_[v] = kNone;
    }
    touched_.clear();
  }

  void visit(std::uint32_t v, double d, std::uint32_t parent) {
    if (dist_[v] == kInfinity) touched_.push_back(v);
    dist_[v] = d;
    parent_[v] = parent;
  }

  /// One edge looked at, counted against max_cycle_work (in the shared budget once per
  /// kWorkBatch edges and at the end of each search).
  void count_work() {
    if (++unrecorded_work_ == kWorkBatch) record_work();
  }

  void record_work() {
    if (!budget_.spend(std::exchange(unrecorded_work_, 0))) {
      throw SearchLimit(
          "product search: the cycle searches exceeded SearchOptions::max_cycle_work = " +
          str(budget_.limit()) + " edge relaxations (at accepting state " + str(to_) +
          "); raise the limit or simplify the specification");
    }
  }

  bool in_scc(std::uint32_t v) const {
    return sccs_ == nullptr || sccs_->component[v] == sccs_->component[to_];
  }

  /// Unit costs: the first edge to `to` found breadth-first closes a shortest path.
  double breadth_first() {
    queue_.clear();
    queue_.push_back(from_);
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      const std::uint32_t u = queue_[head];
      for (std::uint32_t v : a_.graph.successors(u)) {
        count_work();
        if (v == to_) {
          closing_ = u;
          return dist_[u] + 1;
        }
        if (dist_[v] == kInfinity && v != from_ && in_scc(v)) {
          visit(v, dist_[u] + 1, u);
          queue_.push_back(v);
        }
      }
    }
    return kInfinity;
  }

  double dijkstra() {
    heap_.clear();
    push(0, from_);
    double best = kInfinity;
    while (!heap_.empty()) {
      const auto [d, u] = pop();
      if (d >= best) break;  // nonnegative costs: nothing later closes a cheaper path
      if (d > dist_[u]) continue;
      relax_edges(u, d, best);
    }
    return best;
  }

  /// Dijkstra on (distance + bound): the bound is consistent (a distance to a set holding the
  /// target), so a popped key never exceeds the cost of a path closed through its state. With
  /// unit costs the keys are integers and never decrease: a bucket per key replaces the heap
  /// (whose logarithm otherwise costs more than the relaxations saved).
  double a_star() {
    const std::vector<GoalBound>& bounds = *bounds_;
    const double first = bounds[from_].distance;
    component_ = bounds[to_].component;
    double best = kInfinity;
    if (costs_.unit()) {
      buckets_.reset(static_cast<std::uint64_t>(first));
      buckets_.push(static_cast<std::uint64_t>(first), from_);
      std::uint64_t f = 0;
      std::uint32_t u = kNone;
      while (buckets_.pop(f, u)) {
        if (static_cast<double>(f) >= best) break;
        if (static_cast<double>(f) != dist_[u] + bounds[u].distance) continue;  // stale
        relax_a_star(u, dist_[u], best);
      }
      return best;
    }
    heap_.clear();
    push(first, from_);
    while (!heap_.empty()) {
      const auto [f, u] = pop();
      if (f >= best) break;
      if (f != dist_[u] + bounds[u].distance) continue;  // a stale entry
      relax_a_star(u, dist_[u], best);
    }
    return best;
  }

  /// relax_edges for A*: the SCC test and the bound come from one GoalBound (one memory
  /// access: the search is bound by them); a state is queued only if its key stays below the
  /// best path closed so far (an infinite bound: it cannot reach the target).
  void relax_a_star(std::uint32_t u, double d, double& best) {
    for (std::uint32_t e = a_.graph.first_edge(u); e < a_.graph.end_edge(u); ++e) {
      const std::uint32_t v = a_.graph.targets[e];
      count_work();
      const GoalBound& bound = (*bounds_)[v];
      if (bound.component != component_) continue;
      const double nd = d + (costs_.unit() ? 1.0 : costs_.system_edge(u, v));
      if (v == to_) {
        if (nd < best) {
          best = nd;
          closing_ = u;
        }
      } else if (nd < dist_[v]) {
        if (const double f = nd + bound.distance; f < best) {
          visit(v, nd, u);
          if (costs_.unit()) {
            buckets_.push(static_cast<std::uint64_t>(f), v);
          } else {
            push(f, v);
          }
        }
      }
    }
  }

  /// Relaxes u's edges at distance d: an edge into `to` may close a cheaper path (`best`).
  void relax_edges(std::uint32_t u, double d, double& best) {
    for (std::uint32_t e = a_.graph.first_edge(u); e < a_.graph.end_edge(u); ++e) {
      const std::uint32_t v = a_.graph.targets[e];
      count_work();
      if (!in_scc(v)) continue;
      const double nd = d + (costs_.unit() ? 1.0 : costs_.system_edge(u, v));
      if (v == to_) {
        if (nd < best) {
          best = nd;
          closing_ = u;
        }
      } else if (v != from_ && nd < dist_[v]) {
        visit(v, nd, u);
        push(nd, v);
      }
    }
  }

  /// A min-heap on (key, id) kept across searches, so that a search allocates nothing.
  void push(double key, std::uint32_t v) {
    heap_.emplace_back(key, v);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  }
  std::pair<double, std::uint32_t> pop() {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto top = heap_.back();
    heap_.pop_back();
    return top;
  }

  const Product& a_;
  const Sccs* sccs_;
  const EdgeCosts& costs_;
  WorkBudget& budget_;
  const std::vector<GoalBound>* bounds_;
  std::uint32_t component_ = kNone;  ///< the target's SCC (A*)
  MonotoneBuckets buckets_;
  std::size_t unrecorded_work_ = 0;
  std::uint32_t from_ = kNone;
  std::uint32_t to_ = kNone;
  std::uint32_t closing_ = kNone;  ///< the last state of the path (its edge enters `to`)
  std::vector<double> dist_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> touched_;
  std::vector<std::uint32_t> queue_;
  std::vector<std::pair<double, std::uint32_t>> heap_;
};

}  // namespace tlmp::automata::search_detail
