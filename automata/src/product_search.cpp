#include "tlmp/automata/product_search.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tlmp/automata/graph.hpp"

#include "graph_detail.hpp"

namespace tlmp::automata {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNone = Product::kNone;
constexpr std::uint32_t kStart = Product::kStart;

/// Integral costs up to this bound use Dial's bucket queue: its pop scans at most this many
/// buckets, so beyond it a binary heap is the better queue.
constexpr double kMaxBucketEdgeCost = 256;
/// Integral distances stay exact in a double below 2^53.
constexpr double kMaxExactInteger = 9007199254740992.0;

[[noreturn]] void bad_input(const std::string& what) {
  throw std::invalid_argument("product search: " + what);
}

std::string str(std::size_t i) { return std::to_string(i); }

bool is_start(const Product& a, std::uint32_t p) { return a.system[p] == kStart; }

/// A goal that halts: the robot is never in Start, so a Start state never halts.
bool is_halting_goal(const Product& a, std::uint32_t p) { return a.halting[p] && !is_start(a, p); }

/// An accepting state with a cycle through it (a non-trivial SCC) that does not halt.
bool is_cycle_goal(const Product& a, const Sccs& sccs, std::uint32_t p) {
  return a.accepting[p] && !a.halting[p] && !sccs.trivial[sccs.component[p]];
}

void check_cost(double c, const char* field, std::size_t i) {
  if (!(c >= 0) || !std::isfinite(c)) {
    bad_input(std::string("LetteredSystem::") + field + "[" + str(i) + "] = " + std::to_string(c) +
              " must be finite and nonnegative");
  }
}

/// The sizes the search relies on (O(|initial| + |D|)); a mismatch would otherwise index out
/// of bounds.
void check_product_shape(const Product& a, const LetteredSystem& d) {
  const std::size_t n = a.num_states();
  if (a.graph.num_vertices() != n || a.buchi.size() != n) {
    bad_input("Product::graph has " + str(a.graph.num_vertices()) + " vertices and " +
              str(a.buchi.size()) + " Büchi states but there are " + str(n) + " states");
  }
  if (a.graph.offsets.empty() || a.graph.offsets.front() != 0 ||
      a.graph.offsets.back() != a.graph.targets.size()) {
    bad_input("Product::graph offsets do not run from 0 to the number of targets");
  }
  if (a.accepting.size() != n || a.halting.size() != n) {
    bad_input("Product::accepting and Product::halting must have one entry per state (" + str(n) +
              ")");
  }
  for (std::uint32_t p : a.initial) {
    if (p >= n) bad_input("initial product state " + str(p) + " of " + str(n));
  }
  const std::size_t system_states = d.graph.num_vertices();
  if (!d.edge_cost.empty() && d.edge_cost.size() != d.graph.num_edges()) {
    bad_input("LetteredSystem::edge_cost has " + str(d.edge_cost.size()) + " entries for " +
              str(d.graph.num_edges()) + " edges");
  }
  if (!d.halt_cost.empty() && d.halt_cost.size() != system_states) {
    bad_input("LetteredSystem::halt_cost has " + str(d.halt_cost.size()) + " entries for " +
              str(system_states) + " states");
  }
  if (!d.initial_cost.empty() && d.initial_cost.size() != d.initial.size()) {
    bad_input("LetteredSystem::initial_cost has " + str(d.initial_cost.size()) + " entries for " +
              str(d.initial.size()) + " initial states");
  }
  for (std::size_t i = 0; i < d.edge_cost.size(); ++i) check_cost(d.edge_cost[i], "edge_cost", i);
  for (std::size_t i = 0; i < d.halt_cost.size(); ++i) check_cost(d.halt_cost[i], "halt_cost", i);
  for (std::size_t i = 0; i < d.initial_cost.size(); ++i) {
    check_cost(d.initial_cost[i], "initial_cost", i);
  }
}

/// Product state p's system state is Start or one of D's.
void check_system_state(const Product& a, const LetteredSystem& d, std::uint32_t p) {
  if (a.system[p] != kStart && a.system[p] >= d.graph.num_vertices()) {
    bad_input("product state " + str(p) + " has system state " + str(a.system[p]) +
              " but the LetteredSystem has " + str(d.graph.num_vertices()));
  }
}

/// Whether every target t satisfies low ≤ t < high: one unsigned comparison per edge, OR-ed
/// without an early exit, so that the compiler vectorises the scan.
bool edges_within(const std::vector<std::uint32_t>& targets, std::size_t low, std::size_t high) {
  if (low >= high) return targets.empty();
  const auto base = static_cast<std::uint32_t>(low);
  const auto width = static_cast<std::uint32_t>(high - low);
  std::uint32_t outside = 0;
  for (const std::uint32_t t : targets) outside |= static_cast<std::uint32_t>(t - base >= width);
  return outside == 0;
}

/// check_product_shape, then every state and edge (O(|A|)): what a search over all of A relies
/// on.
void check_product(const Product& a, const LetteredSystem& d) {
  check_product_shape(a, d);
  const std::size_t n = a.num_states();
  // One OR-ed comparison per state without an early exit (vectorised); the search for the
  // culprit only when there is one.
  std::uint32_t decreases = 0;
  for (std::size_t p = 0; p < n; ++p) {
    decreases |= static_cast<std::uint32_t>(a.graph.offsets[p] > a.graph.offsets[p + 1]);
  }
  for (std::size_t p = 0; decreases != 0 && p < n; ++p) {
    if (a.graph.offsets[p] > a.graph.offsets[p + 1]) {
      bad_input("Product::graph offsets decrease at state " + str(p));
    }
  }
  const std::size_t system_states = d.graph.num_vertices();
  // build_product puts the Start states first: then "t is Start" is t < leading_starts, and
  // only other layouts need the per-state test in the edge loop below.
  std::size_t starts = 0;
  std::size_t leading_starts = 0;
  for (std::size_t p = 0; p < n; ++p) {
    if (a.system[p] == kStart) {
      if (starts++ == p) leading_starts = p + 1;
    } else if (a.system[p] >= system_states) {
      bad_input("product state " + str(p) + " has system state " + str(a.system[p]) +
                " but the LetteredSystem has " + str(system_states));
    }
  }
  const bool starts_lead = starts == leading_starts;
  if (starts_lead && edges_within(a.graph.targets, leading_starts, n)) return;
  // Some edge is bad (or Start states are interleaved): find it for the message.
  for (std::size_t e = 0; e < a.graph.targets.size(); ++e) {
    const std::uint32_t t = a.graph.targets[e];
    if (t >= n) bad_input("product edge " + str(e) + " targets state " + str(t) + " of " + str(n));
    if (starts_lead ? t < leading_starts : is_start(a, t)) {
      bad_input("product edge " + str(e) + " enters the Start state " + str(t) +
                " (nothing may enter Start)");
    }
  }
}

void check_sccs(const Product& a, const Sccs& sccs) {
  if (sccs.component.size() != a.num_states() || sccs.trivial.size() != sccs.count) {
    bad_input("the Sccs do not belong to this product (" + str(sccs.component.size()) +
              " components for " + str(a.num_states()) + " states)");
  }
  for (std::uint32_t c : sccs.component) {
    if (c >= sccs.count) bad_input("Sccs::component " + str(c) + " of " + str(sccs.count));
  }
}

void check_options(const SearchOptions& options) {
  if (!(options.beta >= 0) || !std::isfinite(options.beta)) {
    bad_input("SearchOptions::beta = " + std::to_string(options.beta) +
              " must be finite and nonnegative");
  }
}

/// The prices of A's edges (header: D's edge costs, the Start edges' initial costs, the stutter
/// loop's halt cost), looked up in D: a product edge p → p' moves D from system[p] to
/// system[p'].
class EdgeCosts {
 public:
  EdgeCosts(const Product& a, const LetteredSystem& d) : a_(a), d_(d) {
    if (!d.initial_cost.empty()) {
      initial_cost_of_.assign(d.graph.num_vertices(), kInfinity);
      for (std::size_t i = 0; i < d.initial.size(); ++i) {
        const std::uint32_t q0 = d.initial[i];
        if (q0 >= initial_cost_of_.size()) bad_input("LetteredSystem::initial " + str(q0));
        initial_cost_of_[q0] = std::min(initial_cost_of_[q0], d.initial_cost[i]);
      }
    }
    for (double c : d.edge_cost) {
      integral_ = integral_ && std::floor(c) == c && c <= kMaxBucketEdgeCost;
      max_edge_cost_ = std::max(max_edge_cost_, c);
    }
  }

  bool unit() const { return d_.edge_cost.empty(); }
  /// Every edge between D states costs an integer of at most kMaxBucketEdgeCost.
  bool integral() const { return integral_; }
  double max_edge_cost() const { return max_edge_cost_; }

  /// The cost of product edge p → p' (either kind).
  double edge(std::uint32_t p, std::uint32_t p2) const {
    return is_start(a_, p) ? start_edge(p2) : system_edge(p, p2);
  }

  /// p → p' with p not a Start state: the D edge system[p] → system[p'] (the cheapest one if D
  /// has parallel edges).
  double system_edge(std::uint32_t p, std::uint32_t p2) const {
    if (unit()) return 1;
    const std::uint32_t q = a_.system[p];
    const std::uint32_t q2 = a_.system[p2];
    double best = kInfinity;
    for (std::uint32_t e = d_.graph.first_edge(q); e < d_.graph.end_edge(q); ++e) {
      if (d_.graph.targets[e] == q2) best = std::min(best, d_.edge_cost[e]);
    }
    if (best == kInfinity) {
      bad_input("product edge " + str(p) + " -> " + str(p2) + " has no system edge " + str(q) +
                " -> " + str(q2));
    }
    return best;
  }

  /// (Start, s) → p': D' enters its initial state system[p'].
  double start_edge(std::uint32_t p2) const {
    if (initial_cost_of_.empty()) return 0;
    const double c = initial_cost_of_[a_.system[p2]];
    if (c == kInfinity) {
      bad_input("product edge from Start to " + str(p2) + ": system state " + str(a_.system[p2]) +
                " is not initial");
    }
    return c;
  }

  double halt(std::uint32_t p) const {
    return d_.halt_cost.empty() ? 0 : d_.halt_cost[a_.system[p]];
  }

 private:
  const Product& a_;
  const LetteredSystem& d_;
  /// Start → q costs per D state (empty: 0), so that a Start edge costs O(1).
  std::vector<double> initial_cost_of_;
  bool integral_ = true;
  double max_edge_cost_ = 1;
};

// ---- shortest cycles through one goal ----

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
constexpr std::size_t kWorkBatch = 4096;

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

  /// A* keys with unit costs: one LIFO bucket per integral key from the first one, popped in
  /// increasing key order (keys pushed are never below the key last popped: the bound is
  /// consistent); the buckets keep their capacity across searches.
  class MonotoneBuckets {
   public:
    void reset(std::uint64_t first_key) {
      for (std::size_t k = 0; k < used_; ++k) buckets_[k].clear();
      base_ = first_key;
      current_ = 0;
      head_ = 0;
      used_ = 0;
    }
    void push(std::uint64_t key, std::uint32_t v) {
      const std::size_t k = key - base_;
      if (k >= buckets_.size()) buckets_.resize(k + 1);
      buckets_[k].push_back(v);
      used_ = std::max(used_, k + 1);
    }
    bool pop(std::uint64_t& key, std::uint32_t& v) {
      while (current_ < used_ && head_ == buckets_[current_].size()) {
        ++current_;
        head_ = 0;
      }
      if (current_ == used_) return false;
      key = base_ + current_;
      v = buckets_[current_][head_++];
      return true;
    }

   private:
    std::vector<std::vector<std::uint32_t>> buckets_;
    std::uint64_t base_ = 0;
    std::size_t current_ = 0;
    std::size_t head_ = 0;  ///< the next item of the current bucket (FIFO)
    std::size_t used_ = 0;
  };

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

/// The A* bounds of the cycle searches: every state's distance to the nearest cycle goal (a
/// multi-source backward search over all of them; +infinity where none is reachable), a lower
/// bound on its distance to any one goal and consistent, being a distance; and its SCC.
std::vector<GoalBound> goal_bounds(const Product& a, const Sccs& sccs,
                                   const CsrGraph& predecessors, const EdgeCosts& costs,
                                   const std::vector<std::uint32_t>& cycle_goals) {
  std::vector<GoalBound> bounds(a.num_states());
  for (std::uint32_t p = 0; p < a.num_states(); ++p) bounds[p] = {kInfinity, sccs.component[p]};
  if (costs.unit()) {
    std::vector<std::uint32_t> queue;
    queue.reserve(a.num_states());
    for (std::uint32_t g : cycle_goals) {
      bounds[g].distance = 0;
      queue.push_back(g);
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t u = queue[head];
      for (std::uint32_t v : predecessors.successors(u)) {
        if (bounds[v].distance == kInfinity) {
          bounds[v].distance = bounds[u].distance + 1;
          queue.push_back(v);
        }
      }
    }
    return bounds;
  }
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (std::uint32_t g : cycle_goals) {
    bounds[g].distance = 0;
    heap.emplace(0, g);
  }
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d > bounds[u].distance) continue;
    for (std::uint32_t v : predecessors.successors(u)) {
      const double nd = d + costs.edge(v, u);  // v may be a Start state: costs.edge prices it
      if (nd < bounds[v].distance) {
        bounds[v].distance = nd;
        heap.emplace(nd, v);
      }
    }
  }
  return bounds;
}

// ---- the backward pass ----

/// Dial's bucket queue for integral costs: keys in [floor, floor + C] sit in a ring of FIFO
/// buckets (a power of two above C, so that a key's bucket is a mask, not a division), and
/// push and pop are O(1) (pop scans at most C + 1 buckets). For unit costs it is a
/// breadth-first queue.
class BucketQueue {
 public:
  explicit BucketQueue(double max_edge_cost)
      : buckets_(std::bit_ceil(static_cast<std::size_t>(max_edge_cost) + 1)),
        mask_(buckets_.size() - 1) {}

  bool empty() const { return count_ == 0; }

  void push(double key, std::uint32_t v) {
    const auto k = static_cast<std::uint64_t>(key);
    buckets_[k & mask_].items.push_back(v);
    // min_key() may have scanned past the key just settled outside the queue, and a zero-cost
    // edge from there pushes that key again.
    floor_ = std::min(floor_, k);
    ++count_;
  }

  /// The least key queued (the queue is not empty). Invariant: floor ≤ every key queued, and
  /// every key queued is at most the key last settled plus C.
  double min_key() {
    while (current().head == current().items.size()) ++floor_;
    return static_cast<double>(floor_);
  }

  std::pair<double, std::uint32_t> pop() {
    const double key = min_key();
    Bucket& b = current();
    const std::uint32_t v = b.items[b.head++];
    if (b.head == b.items.size()) {
      b.items.clear();
      b.head = 0;
    }
    --count_;
    return {key, v};
  }

  /// A key settled outside the queue (a goal's own value, never above min_key()).
  void advance(double key) { floor_ = std::max(floor_, static_cast<std::uint64_t>(key)); }

 private:
  /// Every key queued in a bucket is the same: the ring spans more than [floor, floor + C].
  struct Bucket {
    std::vector<std::uint32_t> items;
    std::size_t head = 0;
  };
  Bucket& current() { return buckets_[floor_ & mask_]; }

  std::vector<Bucket> buckets_;
  std::uint64_t mask_;
  std::uint64_t floor_ = 0;
  std::size_t count_ = 0;
};

/// A binary heap on (key, state) for real costs.
class HeapQueue {
 public:
  bool empty() const { return heap_.empty(); }
  void push(double key, std::uint32_t v) { heap_.emplace(key, v); }
  double min_key() const { return heap_.top().first; }
  std::pair<double, std::uint32_t> pop() {
    const auto top = heap_.top();
    heap_.pop();
    return top;
  }
  void advance(double) {}

 private:
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap_;
};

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
        policy.next[v] = u;
        own[v] = false;
        queue.push(nd, v);
      } else if (nd == policy.cost[v] && !own[v] && u < policy.next[v]) {
        policy.next[v] = u;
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
    policy.next[p] = best;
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
      if (c < policy.cost[p] || (c == policy.cost[p] && p2 < policy.next[p])) {
        policy.cost[p] = c;
        policy.next[p] = p2;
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

/// Threads for the cycle searches: SearchOptions::threads, or when it is 0 the machine's (at
/// most kMaxAutomaticThreads: each thread holds 12 bytes of scratch per product state), if the
/// searches are many and the product large enough to pay for starting them.
unsigned cycle_search_threads(const Product& a, std::size_t searches, const SearchOptions& options) {
  if (searches < 2) return 1;
  if (options.threads != 0) return static_cast<unsigned>(std::min<std::size_t>(options.threads, searches));
  constexpr std::size_t kWorthSharing = std::size_t{1} << 20;  // goals × states
  constexpr std::size_t kMaxAutomaticThreads = 8;
  if (searches * a.num_states() < kWorthSharing) return 1;
  return static_cast<unsigned>(std::clamp<std::size_t>(
      std::thread::hardware_concurrency(), 1, std::min(searches, kMaxAutomaticThreads)));
}

/// Each cycle goal's own cycle: its shortest cycle (PathSearch::cycle), its first step and its
/// value β × cost. The searches are independent, so the threads take goals in turn from a
/// shared counter, each with its own scratch arrays, and write only their goals' entries: a
/// goal's search is the same whichever thread runs it, and so is the policy. The first error
/// (SearchLimit when the shared budget is spent) stops the others and is rethrown.
void find_goal_cycles(const Product& a, const Sccs& sccs, const EdgeCosts& costs,
                      const std::vector<GoalBound>& bounds,
                      const std::vector<std::uint32_t>& cycle_goals, const SearchOptions& options,
                      Policy& policy) {
  WorkBudget budget(options.max_cycle_work);
  std::atomic<std::size_t> next_goal{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto worker = [&] {
    try {
      PathSearch cycles(a, &sccs, costs, budget, &bounds);
      while (!failed.load(std::memory_order_relaxed)) {
        const std::size_t i = next_goal.fetch_add(1, std::memory_order_relaxed);
        if (i >= cycle_goals.size()) break;
        const std::uint32_t g = cycle_goals[i];
        policy.own_cycle_cost[g] = cycles.cycle(g);
        policy.next[g] = cycles.first_step();
        policy.cost[g] = options.beta * policy.own_cycle_cost[g];
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  const unsigned threads = cycle_search_threads(a, cycle_goals.size(), options);
  {
    std::vector<std::jthread> helpers;
    helpers.reserve(threads - 1);
    for (unsigned t = 1; t < threads; ++t) helpers.emplace_back(worker);
    worker();
  }  // the helpers join here
  if (error) std::rethrow_exception(error);
  policy.cycle_work = budget.spent();
}

/// feedback_policy on checked input; `sccs` is null only when no accepting state lacks the
/// stutter loop, so that there are no cycle goals to find.
Policy policy_of(const Product& a, const LetteredSystem& d, const Sccs* sccs,
                 const SearchOptions& options) {
  const EdgeCosts costs(a, d);
  const std::size_t n = a.num_states();
  Policy policy;
  policy.next.assign(n, kNone);
  policy.cost.assign(n, kInfinity);
  policy.own_cycle_cost.assign(n, kInfinity);

  // A's predecessors as a reversed copy of its graph, made only for the searches that need it.
  std::optional<CsrGraph> reversed_graph;
  const auto predecessors = [&]() -> const CsrGraph& {
    if (!reversed_graph) reversed_graph = detail::reversed_unchecked(a.graph);
    return *reversed_graph;
  };
  // The goals' own values V(g) = β × (halt cost, or shortest cycle cost).
  std::vector<std::uint32_t> cycle_goals;
  for (std::uint32_t p = 0; p < n; ++p) {
    if (is_halting_goal(a, p)) {
      policy.own_cycle_cost[p] = costs.halt(p);
      policy.next[p] = p;
      policy.cost[p] = options.beta * policy.own_cycle_cost[p];
    } else if (sccs != nullptr && is_cycle_goal(a, *sccs, p) && !is_start(a, p)) {
      cycle_goals.push_back(p);
    }
  }
  if (!cycle_goals.empty()) {
    const std::vector<GoalBound> bounds = goal_bounds(a, *sccs, predecessors(), costs, cycle_goals);
    find_goal_cycles(a, *sccs, costs, bounds, cycle_goals, options, policy);
  }

  const std::vector<std::uint32_t> goals = goals_by_value(a, policy);
  if (costs.unit() && bucket_queue_fits(a, costs, goals, policy) && fits_levels(a, goals, policy)) {
    const std::vector<std::uint32_t> level =
        PairPredecessors::applies(a, d) ? levels_on_pairs(a, d, goals, policy)
                                        : levels_on_reversed_graph(a, predecessors(), goals, policy);
    breadth_first_pass(a, level, policy);
  } else if (bucket_queue_fits(a, costs, goals, policy)) {
    backward_pass(a, predecessors(), costs, goals, BucketQueue(costs.max_edge_cost()), policy);
  } else {
    backward_pass(a, predecessors(), costs, goals, HeapQueue(), policy);
  }
  finish_start_states(a, costs, policy);
  return policy;
}

}  // namespace

bool needs_sccs(const Product& a) {
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    // `&` rather than `&&`: the one branch is taken only at the answer, where a short circuit
    // would mispredict at every accepting state (every |S|-th one in the (q, s) order).
    if (a.accepting[p] & !a.halting[p] && !is_start(a, p)) return true;
  }
  return false;
}

Policy feedback_policy(const Product& a, const LetteredSystem& d, const Sccs& sccs,
                       const SearchOptions& options) {
  check_options(options);
  check_product(a, d);
  check_sccs(a, sccs);
  return policy_of(a, d, &sccs, options);
}

Policy halting_policy(const Product& a, const LetteredSystem& d, const SearchOptions& options) {
  check_options(options);
  check_product(a, d);
  if (needs_sccs(a)) {
    bad_input("halting_policy: the product has accepting states without a stutter "
              "loop, so the SCCs are needed to find the accepting cycles");
  }
  return policy_of(a, d, nullptr, options);
}

std::optional<ProductLasso> best_lasso(const Product& a, const LetteredSystem& d,
                                       const Policy& policy, const SearchOptions& options,
                                       std::optional<std::uint32_t> from) {
  check_options(options);
  // Only the states the lasso visits are checked one by one (a co-safe lasso is a walk of the
  // policy); the whole product only when a cycle has to be searched.
  check_product_shape(a, d);
  const std::size_t n = a.num_states();
  if (policy.next.size() != n || policy.cost.size() != n || policy.own_cycle_cost.size() != n) {
    bad_input("the Policy does not belong to this product (" + str(policy.next.size()) +
              " entries for " + str(n) + " states)");
  }
  std::uint32_t start = kNone;
  if (from) {
    if (*from >= n) bad_input("best_lasso from state " + str(*from) + " of " + str(n));
    start = *from;
  } else {
    for (std::uint32_t p : a.initial) {
      if (start == kNone || policy.cost[p] < policy.cost[start] ||
          (policy.cost[p] == policy.cost[start] && p < start)) {
        start = p;
      }
    }
  }
  if (start == kNone || !policy.can_accept(start)) return std::nullopt;

  const EdgeCosts costs(a, d);
  ProductLasso lasso;
  std::uint32_t p = start;
  check_system_state(a, d, p);
  while (policy.own_cycle_cost[p] == kInfinity) {
    const std::uint32_t next = policy.next[p];
    if (next == kNone || next >= n || lasso.prefix.size() >= n) {
      throw std::logic_error("best_lasso: the policy from state " + str(start) +
                             " does not lead to a goal");
    }
    check_system_state(a, d, next);
    lasso.prefix.push_back(p);
    lasso.prefix_cost += costs.edge(p, next);
    p = next;
  }
  if (is_halting_goal(a, p)) {
    lasso.cycle = {p};
    lasso.halts = true;
    lasso.cycle_cost = costs.halt(p);
  } else {
    // The cycle starts with the policy's step from p, the first step of the shortest cycle
    // feedback_policy found, and returns by a shortest path: the same cost, whichever of the
    // equally short returns the search picks.
    check_product(a, d);
    const std::uint32_t first = policy.next[p];
    if (first >= n) {
      throw std::logic_error("best_lasso: goal " + str(p) + " has no step on its cycle");
    }
    lasso.cycle = {p};
    lasso.cycle_cost = costs.edge(p, first);
    if (first != p) {
      WorkBudget budget(options.max_cycle_work);
      PathSearch search(a, nullptr, costs, budget);
      const double back = search.run(first, p);
      if (back == kInfinity) {
        throw std::logic_error("best_lasso: the cycle of goal " + str(p) + " does not return");
      }
      const std::vector<std::uint32_t> path = search.states();
      lasso.cycle.insert(lasso.cycle.end(), path.begin(), path.end());
      lasso.cycle_cost += back;
    }
  }
  lasso.cost = lasso.prefix_cost + options.beta * lasso.cycle_cost;
  return lasso;
}

bool is_accepting_product_lasso(const Product& a, const ProductLasso& lasso,
                                std::optional<std::uint32_t> from) {
  const std::size_t n = a.num_states();
  if (lasso.cycle.empty()) return false;
  const auto valid = [&](std::uint32_t p) { return p < n; };
  if (!std::ranges::all_of(lasso.prefix, valid) || !std::ranges::all_of(lasso.cycle, valid)) {
    return false;
  }
  const auto edge = [&](std::uint32_t p, std::uint32_t p2) {
    return std::ranges::find(a.graph.successors(p), p2) != a.graph.successors(p).end();
  };
  const std::uint32_t start = lasso.prefix.empty() ? lasso.cycle.front() : lasso.prefix.front();
  if (from ? start != *from : std::ranges::find(a.initial, start) == a.initial.end()) return false;
  for (std::size_t i = 0; i + 1 < lasso.prefix.size(); ++i) {
    if (!edge(lasso.prefix[i], lasso.prefix[i + 1])) return false;
  }
  if (!lasso.prefix.empty() && !edge(lasso.prefix.back(), lasso.cycle.front())) return false;
  if (lasso.halts) {
    return lasso.cycle.size() == 1 && is_halting_goal(a, lasso.cycle.front());
  }
  for (std::size_t i = 0; i < lasso.cycle.size(); ++i) {
    if (!edge(lasso.cycle[i], lasso.cycle[(i + 1) % lasso.cycle.size()])) return false;
  }
  return std::ranges::any_of(lasso.cycle, [&](std::uint32_t p) { return a.accepting[p]; });
}

}  // namespace tlmp::automata
