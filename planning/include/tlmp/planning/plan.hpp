#pragma once
/// \file
/// Discrete plans on the triangulated workspace (paper Sec. V, Algorithms 1–2): the product of
/// the FTS D' with the Büchi automaton of φ, its SCCs, the optimal accepting lasso under the
/// `hops` (fewest discrete steps, the paper's plan) or `length` (Euclidean length through the
/// crossing points) cost, the feedback policy for replanning (Algorithm 3), and a diagnosis
/// when no plan exists.
///
/// Cost models. `hops`: the product is built over the FTS itself (Def. 2), one unit per
/// triangle crossed. `length`: the product is built over the crossing system, whose states are
/// (triangle, the edge it was entered by — or the start point): a step from q to q' costs the
/// distance from q's entry point to the midpoint of the edge shared with q' (so costs are
/// exact Euclidean lengths of the polyline through edge midpoints, as in P_MAS_TG and LOMAP);
/// halting costs the distance from the entry point to the centroid.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/formula.hpp"

namespace tlmp::planning {

enum class CostModel { Hops, Length };

struct PlanOptions {
  CostModel cost = CostModel::Hops;
  double beta = 1;  ///< weight of the cycle cost: prefix + β × cycle
  automata::ProductOptions product;
  std::size_t max_cycle_work = automata::SearchOptions{}.max_cycle_work;
  /// Threads for the product search's cycle searches (automata::SearchOptions::threads; 0:
  /// the machine's when there is enough work). The plan is the same on any number.
  unsigned threads = 0;
  /// Whether every accepting cycle is searched exactly (automata::SearchOptions::optimal):
  /// the optimal lasso, at a cost that grows with the square of the product for recurrence
  /// tasks; by default a few are, and the plan is optimal when the lower bounds prove it.
  bool optimal = false;
};

/// One step of a plan: in `triangle`, the automaton in `buchi` after reading its label.
/// `point` is where the robot enters the triangle: the start point for the first step, the
/// midpoint of the crossed edge otherwise; for a halting cycle, the centroid it stops at.
struct PlanStep {
  abstraction::TriangleId triangle;
  automata::StateId buchi;
  abstraction::Point point = abstraction::Point::Zero();
};

struct PlanStats {
  std::size_t triangles = 0;
  std::size_t fts_edges = 0;           ///< directed edges of D (each shared edge twice)
  std::size_t buchi_states = 0;
  std::size_t product_states = 0;      ///< reachable states of A (including (Start, s0))
  std::size_t product_edges = 0;
  std::size_t halting_states = 0;      ///< states with the stutter loop
  /// SCCs of the product (Tarjan), when the search needed them: not for a product whose
  /// accepting states all halt (co-safe specifications), see automata::needs_sccs.
  std::optional<std::size_t> sccs;
  std::size_t full_product_states = 0; ///< |Q| · |S| + |S0|: the count the paper reports
  std::size_t memory_bytes = 0;        ///< product + policy
  /// Edge relaxations of the accepting-cycle searches (automata::Policy::cycle_work).
  std::size_t cycle_work = 0;
  double seconds_product = 0;
  double seconds_search = 0;           ///< SCCs, policy and lasso
};

/// Why no plan exists.
struct Diagnosis {
  enum class Kind {
    FormulaUnsatisfiable,     ///< L(B) = ∅: no world can satisfy φ
    UnreachablePropositions,  ///< some propositions of φ label no triangle reachable from x0
    NoLabelSequence,          ///< no sequence of the label sets present in x0's component
                              ///< satisfies φ (e.g. two regions required at once that no
                              ///< triangle has together)
    Adjacency,                ///< the label sets exist but their adjacency rules φ out
  };
  Kind kind = Kind::FormulaUnsatisfiable;
  std::string message;  ///< one or two sentences for the user
  std::vector<std::string> unreachable_propositions;  ///< for UnreachablePropositions
};

/// A lasso of (triangle, Büchi state) steps: the run is prefix…, cycle…, cycle…, … .
/// When `halts`, the last prefix step is the halting state g entered at its crossing point and
/// the cycle is g once more at its centroid (the stutter loop: the run stays in g), so the
/// points prefix…, cycle[0] are the whole path. Otherwise the cycle points are the crossings of
/// the repeated laps (in the hops model the first entry into cycle[0], from the prefix, may
/// cross another edge of it). With unit costs (hops): prefix_cost = prefix.size() and
/// cycle_cost = cycle.size() crossings for a cycle; prefix_cost = prefix.size() − 1 and
/// cycle_cost = 0 for a halting plan. prefix may be empty only for a cycle that starts in T(x0)
/// (hops model).
struct Plan {
  bool satisfiable = false;
  std::vector<PlanStep> prefix;  ///< from T(x0) (the Start step is not listed)
  std::vector<PlanStep> cycle;   ///< repeated forever; one step when `halts`
  bool halts = false;            ///< the cycle is the stutter loop: stop at the centroid
  double cost = 0;
  double prefix_cost = 0;
  double cycle_cost = 0;
  std::optional<Diagnosis> diagnosis;  ///< when !satisfiable
  PlanStats stats;
};

/// Translator options for φ on this triangulation: when the regions are pairwise disjoint
/// (the paper's case), the regions φ mentions form one exclusive group (Σ = Π, Sec. IV-D).
automata::TranslateOptions translate_options_for(const abstraction::Triangulation& t,
                                                 logic::Formula phi);

/// The product, its SCCs and the feedback policy for one world, automaton and start point,
/// built once; plans and replans are then read off the policy.
class Planner {
 public:
  /// Throws std::invalid_argument if x0 is not in the free space or β is negative or not
  /// finite, automata::ProductLimit or automata::SearchLimit past the limits of `options`.
  /// `t` must outlive the planner (it is borrowed, not copied); `b` is copied.
  Planner(const abstraction::Triangulation& t, const automata::Buchi& b, abstraction::Point x0,
          const PlanOptions& options = {});
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// The optimal plan from x0 (or the diagnosis).
  const Plan& plan() const;

  /// Algorithm 3, line 15: the optimal plan from the point x with the automaton in state s
  /// (what is already satisfied is not redone). Uses the policy when (T(x), s) is a product
  /// state of the hops model; otherwise (length model, or a state not reachable from x0)
  /// builds the product afresh from there. Either way the plan's first step is (T(x), s), at
  /// x: s is the state after reading h(T(x)), which is not read again. Throws
  /// std::invalid_argument when x is outside the free space or s is not a state of B.
  Plan replan(abstraction::Point x, automata::StateId s) const;

  /// The policy's next step from (q, s) in O(1) (hops model): the next triangle and
  /// automaton state, (q, s) itself when the plan halts there, nothing when acceptance is
  /// impossible from (q, s) or (q, s) is not a product state. In the length model (q, s)
  /// stands for the product states of q entered by any edge: the cheapest of them is taken.
  std::optional<PlanStep> next_step(abstraction::TriangleId q, automata::StateId s) const;
  /// Remark 1's violation check: false when no accepting continuation exists from (q, s).
  /// O(1) through the policy when (q, s) is a product state; otherwise (a pair not reachable
  /// from x0, e.g. after a teleport) it is decided by a fresh product from q.
  bool can_accept(abstraction::TriangleId q, automata::StateId s) const;

  const automata::Product& product() const;
  const automata::Policy& policy() const;
  /// D' as searched: planning_system(t, b, x0, cost), in the length model with a tie-breaking
  /// cost of 1e-10 × the mean crossing length added to every edge (so that, among lassos of
  /// equal length, the one with fewest steps is chosen; plan costs are exact lengths).
  const automata::LetteredSystem& system() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The system D' the product is built over, for a start point x0: the FTS (hops: states are
/// triangles, Q0 = {T(x0)}, unit costs) or the crossing system (length: state 3·q + k is
/// "in q, entered by edge k", state 3·|Q| + i with i = T(x0) is "in q0 = T(x0), at x0", with
/// exact costs; the states 3·|Q| + i for i < T(x0) have no edges and are never reached, so that
/// triangle_of needs no x0). Throws std::invalid_argument naming x0 when it is outside the free
/// space. Public for the tests and the benchmark.
automata::LetteredSystem planning_system(const abstraction::Triangulation& t,
                                         const automata::Buchi& b, abstraction::Point x0,
                                         CostModel cost);

/// Why no plan for `b` exists from x0, cheapest explanation first: L(B) = ∅
/// (FormulaUnsatisfiable); else, when even the complete graph over the label sets present in
/// x0's connected component (starting with T(x0)'s) admits no accepting run: the propositions
/// of `b` that label no triangle there (UnreachablePropositions) or, when none is missing,
/// NoLabelSequence; else the adjacency of the triangles is to blame (Adjacency). Meant for a
/// task without plan (on one with a plan it answers Adjacency). Throws std::invalid_argument
/// when x0 is outside the free space.
Diagnosis diagnose(const abstraction::Triangulation& t, const automata::Buchi& b,
                   abstraction::Point x0);

/// The triangle of a state of planning_system(t, b, x0, cost).
abstraction::TriangleId triangle_of(const abstraction::Triangulation& t, CostModel cost,
                                    std::uint32_t system_state);

}  // namespace tlmp::planning
