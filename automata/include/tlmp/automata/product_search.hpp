#pragma once
/// \file
/// Accepting lassos of the product A = D' × B (paper Sec. V, Algorithm 2) and the feedback
/// policy over it (the paper's Conclusion: one offline controller with feedback at the
/// specification level).
///
/// Objective. A lasso is a prefix from an initial state to a goal g, then a cycle through g
/// repeated forever. A goal is either an accepting state on a cycle of A (the cycle returns to
/// g) or a halting state (the cycle is the stutter loop: the robot stops in the triangle).
/// Its cost is prefix cost + β × cycle cost, where an edge costs D's edge cost (1 per step
/// with unit costs: the paper's fewest discrete steps) and the stutter loop costs D's
/// halt_cost. A halting goal always takes its stutter loop (for co-safe specifications the
/// cycle is the stutter self-loop in the final triangle).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "tlmp/automata/product.hpp"

namespace tlmp::automata {

/// The objective's weight and the limits of the search.
struct SearchOptions {
  /// Weight of the cycle cost (β ≥ 0; P_MAS_TG's and LOMAP's prefix + β × suffix).
  double beta = 1;
  /// Limit on the edge relaxations spent computing cycle costs (one search per accepting
  /// state on a cycle), summed over all threads; beyond it the search throws SearchLimit with a
  /// clear message. Whether it is exceeded does not depend on `threads`.
  std::size_t max_cycle_work = 2'000'000'000;
  /// Threads for the cycle searches (one per accepting state on a cycle, independent of each
  /// other): 0 picks std::thread::hardware_concurrency(), at most 8, when there is enough work
  /// to share, else 1; k ≥ 1 uses k threads whenever there are at least two searches. Each
  /// thread holds 12 bytes of scratch per product state. The policy is the same on any number
  /// of threads.
  unsigned threads = 0;
  /// Whether every accepting state on a cycle gets its exact shortest cycle (one search each:
  /// the work grows with the square of the product). When false (the default) only a few do:
  /// one goal per loop of the "nearest next accepting state" rule (found by one backward pass,
  /// so that every state from which acceptance is possible still reaches a goal with a value),
  /// then the goals whose lower bound (distance from the initial states + β × distance to the
  /// nearest next accepting state) is below the best lasso found, cheapest bound first, at most
  /// `candidate_cycles` of them. The lasso from the initial states is then optimal whenever the
  /// bounds close (Policy::optimal_from_initial), and the values elsewhere are costs of lassos
  /// that exist: upper bounds on the optimum.
  bool optimal = false;
  /// When not `optimal`: the most candidate goals searched beyond the loops' goals.
  std::size_t candidate_cycles = 32;
};

/// Thrown when the cycle searches exceed SearchOptions::max_cycle_work.
class SearchLimit : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An accepting lasso of A: prefix[0] is initial; the run is prefix…, cycle[0], …,
/// cycle[m-1], cycle[0], … . When `halts`, cycle is the single halting state (its stutter
/// loop). prefix may be empty only if cycle[0] is initial.
struct ProductLasso {
  std::vector<ProductStateId> prefix;
  std::vector<ProductStateId> cycle;
  bool halts = false;
  double prefix_cost = 0;
  double cycle_cost = 0;
  double cost = 0;  ///< prefix_cost + beta × cycle_cost
};

/// For every product state, its successor on an optimal lasso from there: following `next`
/// from any state with finite cost reaches a goal and then goes round accepting cycles (or
/// halts) forever, so every run it generates is accepting. cost[p] is the optimal lasso cost
/// from p (the cost-to-go); +infinity marks the states from which acceptance is impossible —
/// the violation check of Remark 1.
struct Policy {
  /// next[p] when acceptance is impossible from p.
  static constexpr ProductStateId kNone = kNoProductState;
  /// Per state (by index()): the successor on an optimal lasso; kNone when acceptance is
  /// impossible; p itself when p halts.
  std::vector<ProductStateId> next;
  /// Per state (by index()): the optimal lasso cost from it, +infinity when impossible.
  std::vector<double> cost;
  /// The cycle cost of goal p if the optimum from p is p's own cycle, else +infinity.
  std::vector<double> own_cycle_cost;
  /// Edge relaxations the goals' cycle searches spent (counted against
  /// SearchOptions::max_cycle_work): a machine-independent measure of their effort, the same
  /// on any number of threads; 0 when there are no cycle goals.
  std::size_t cycle_work = 0;
  /// Whether cost at the initial states is proven to be the optimum (always so with
  /// SearchOptions::optimal, or when no goal lies on a cycle; otherwise when the lower bounds of
  /// the goals not searched reach the best lasso found).
  bool optimal_from_initial = true;

  /// Whether an accepting lasso starts at p (Remark 1's violation check is its negation).
  bool can_accept(ProductStateId p) const {
    return cost[p.index()] < std::numeric_limits<double>::infinity();
  }
  /// Whether the policy halts at p (takes its stutter loop).
  bool halts_at(ProductStateId p) const { return next[p.index()] == p; }
};

/// The policy: cycle costs of the goals (per accepting state, a shortest cycle back to it
/// inside its SCC, found by A* with the distance to the nearest such state as the bound; on
/// SearchOptions::threads threads; for every such state with SearchOptions::optimal, else for
/// the few its comment describes), then one multi-source backward Dijkstra from the goals (breadth-first, level by level, for unit costs with
/// integral goal values: the hops model). Deterministic: ties are broken by the smaller state
/// id.
Policy feedback_policy(const Product& a, const LetteredSystem& d, const Sccs& sccs,
                       const SearchOptions& options = {});

/// Whether feedback_policy needs the SCCs of `a`: they only tell which accepting states lie on
/// a cycle, so they are needed iff some accepting state other than Start has no stutter loop.
/// When every accepting state halts (co-safe specifications such as coverage and sequencing,
/// whose accepting states accept every letter forever) the goals are exactly the halting
/// states, emptiness is reachability of one, and Tarjan's pass can be skipped.
bool needs_sccs(const Product& a);

/// feedback_policy for a product that does not need its SCCs (needs_sccs(a) is false), whose
/// goals are therefore all halting states: the same policy as feedback_policy with any correct
/// Sccs, without computing them. Throws std::invalid_argument when needs_sccs(a).
Policy halting_policy(const Product& a, const LetteredSystem& d, const SearchOptions& options = {});

/// The optimal lasso from the best initial state, or from `from` when given (replanning from
/// (T(x), s) in Algorithm 3); nothing when no accepting lasso exists. It follows the policy to
/// the goal and reconstructs the goal's cycle: the policy's step from the goal, then a shortest
/// path back (one search, of at most max_cycle_work edge relaxations).
std::optional<ProductLasso> best_lasso(const Product& a, const LetteredSystem& d,
                                       const Policy& policy, const SearchOptions& options = {},
                                       std::optional<ProductStateId> from = std::nullopt);

/// Whether `lasso` is a lasso of A as documented above (edges exist, prefix starts at an
/// initial state or `from`, the cycle is closed and contains an accepting state or is a
/// halting stutter loop) — an independent check used by the tests.
bool is_accepting_product_lasso(const Product& a, const ProductLasso& lasso,
                                std::optional<ProductStateId> from = std::nullopt);

}  // namespace tlmp::automata
