#pragma once
/// \file
/// The continuous semantics of LTL without next on trajectories (paper Sec. IV-B), evaluated
/// directly on the observation signal — independently of the automata — and the spatial
/// robustness degree of Fainekos & Pappas (TCS 2009).
///
/// x[t] ⊨ φ1 U φ2 iff some s ≥ t has x[s] ⊨ φ2 and x[s'] ⊨ φ1 for all t ≤ s' < s. On a
/// piecewise-constant signal every subformula is constant on every piece, and U is computed
/// backwards over the pieces: on the unbounded last piece φ1 U φ2 = φ2; on an open interval
/// I followed by instant τ, U(I) = φ2(I) ∨ (φ1(I) ∧ U(τ)); on an instant τ followed by I,
/// U(τ) = φ2(τ) ∨ (φ1(τ) ∧ φ1(I) ∧ U(I)) — reaching a later s needs φ1 on [τ, s), which
/// meets I. R, F, G, W, M through their definitions.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/verify/signal.hpp"
#include "tlmp/verify/trajectory.hpp"

namespace tlmp::verify {

/// The truth value of `f` on every piece of `s` (same indexing). Propositions are region names;
/// throws std::invalid_argument for a formula with X (the continuous semantics has no next) or
/// a proposition that names no region of the signal.
std::vector<bool> truth_on_pieces(logic::Formula f, const ObservationSignal& s);

/// Truth of `f` at the signal's first instant: x[t0] ⊨_C f.
bool satisfies(logic::Formula f, const ObservationSignal& s);

/// Why `f` fails at the first instant: the earliest piece at which a responsible subformula
/// fails, found by descending the formula (in negation normal form): a conjunction fails where
/// its earliest-failing conjunct does; G g (and g R h, g U h on its left side) where g (h)
/// first fails; a proposition or negated proposition where it is read; F g, a disjunction,
/// or g U h whose h never comes, at the instant where nothing can satisfy it any more.
struct Failure {
  logic::Formula subformula = logic::Formula::tt();  ///< in negation normal form
  std::size_t piece = 0;
  bool instant = true;
  double time = 0;   ///< the instant, or the open interval's lower end
  double until = 0;  ///< the open interval's upper end (= time for an instant; +∞ possible)
  std::string explanation;  ///< one sentence, e.g. "c holds at t = 3.25, violating !c"
};

/// The failure of `f` on `s`, nothing when it holds. Same preconditions as truth_on_pieces.
std::optional<Failure> explain_violation(logic::Formula f, const ObservationSignal& s);

/// Signed distance of x to region `region` of `w` (as a closed subset of the free space):
/// the distance to its boundary, positive inside, negative outside (Fainekos & Pappas'
/// Dist_d). Throws std::out_of_range for a bad index.
double signed_distance(const abstraction::Workspace& w, std::size_t region,
                       const abstraction::Point& x);

/// The robustness degree of the path with respect to `f`: propositions by signed_distance,
/// ¬ by negation, ∧ / ∨ by min / max, U by sup over s of min(ρ(φ2, s), inf over [t, s) of
/// ρ(φ1)), F / G by sup / inf over time. Computed on the path resampled so that no two
/// consecutive samples are farther apart than `resolution` (plus every point of the path),
/// the final state held forever; ρ > 0 means the path satisfies f with that much room, ρ < 0
/// that it violates it by that much. The signed distance being 1-Lipschitz along the path, a
/// single temporal operator over propositions is exact up to resolution / 2.
/// Throws std::invalid_argument as truth_on_pieces, or for resolution ≤ 0.
double robustness(const abstraction::Workspace& w, logic::Formula f, const TimedPath& path,
                  double resolution);

struct VerifyOptions {
  BoundaryConvention boundaries = BoundaryConvention::Closed;
  bool robustness = true;
  /// Sampling resolution of the robustness; 0: 1/200 of the free space's bounding-box diagonal.
  double robustness_resolution = 0;
};

struct Verdict {
  bool satisfied = false;        ///< f holds and the path stays in the free space
  bool formula_holds = false;    ///< x[t0] ⊨_C f
  /// The first instant or interval where the path is outside the closed free space.
  std::optional<double> leaves_free_space_at;
  std::optional<Failure> failure;  ///< when !formula_holds
  std::optional<double> robustness;
  double robustness_resolution = 0;
  std::size_t pieces = 0;        ///< of the signal evaluated
  double duration = 0;           ///< last time − first time of the path
};

/// The continuous verdict of `path` against `f` in `w`: the signal (under options.boundaries),
/// the truth value, the failure and the robustness. Throws std::invalid_argument as
/// truth_on_pieces.
Verdict verify_trajectory(const abstraction::Workspace& w, logic::Formula f,
                          const TimedPath& path, const VerifyOptions& options = {});

}  // namespace tlmp::verify
