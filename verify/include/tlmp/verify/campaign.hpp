#pragma once
/// \file
/// Property-based verification campaigns: random worlds (random holes and regions),
/// random satisfiable formulas over their regions, random adversaries; each case is planned,
/// executed in closed loop and checked by the independent checkers of this module — the
/// controller certificate, the continuous semantics, and the agreement of the discrete and the
/// continuous verdicts. A case is a pure function of its seed, so a campaign can be split into
/// disjoint seed ranges and merged afterwards (the experiment's CSV, shards and summary table
/// are experiments/campaign's).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/logic/formula.hpp"

namespace tlmp::verify {

struct RandomWorldOptions {
  double width = 10, height = 8;   ///< the boundary is [0, width] × [0, height]
  std::size_t max_holes = 4;       ///< 0..max_holes random convex holes
  std::size_t min_regions = 2, max_regions = 4;
  /// Probability that a region is placed against another one (sharing part of its boundary) or
  /// overlapping it, to exercise the closed-set semantics and non-exclusive labels.
  double touching = 0.3;
  double max_area = 1.5;           ///< mesh max_area written into the world
  /// Probability that the initial point lies inside a region (otherwise outside all of them).
  double start_in_region = 0.25;
  /// Probability that the world is a narrow one instead: a grid of rectangular blocks
  /// (1–2.5 wide, some left out) with corridors 0.5–1 wide between them and the boundary, so
  /// many small triangles, instead of the random convex holes.
  double narrow = 0;
};

/// A random world: random convex holes (disjoint, away from the boundary), random convex
/// regions r1…rK inside the free space or meeting it (some touching or overlapping each other),
/// and an initial point in the free space, outside every region or (start_in_region) inside one. Deterministic for the engine
/// state; validated by abstraction::make_workspace.
abstraction::Workspace random_world(std::mt19937_64& rng, const RandomWorldOptions& options = {});

/// How the closed loop of a case is supervised: event-driven, sampled plain (the paper's Fig.
/// 1, hybrid::Sampling::Plain) or sampled safe (hybrid::Sampling::Safe, no adversary).
enum class CaseMode : std::uint8_t { EventDriven, Sampled, SafeSampled };

struct CampaignOptions {
  RandomWorldOptions world;
  std::size_t formula_size_min = 3, formula_size_max = 10;  ///< randltl tree sizes
  /// Draws of a formula until one is satisfiable in the world (then the case is "skipped").
  std::size_t formula_attempts = 20;
  std::size_t max_teleports = 3;   ///< 0..max_teleports random jumps of the adversary
  double sample_dt = 0.5;          ///< for Sampled cases, when sample_dts is empty
  /// The sampling periods: the sampled cases of seed s use sample_dts[(s / sampled_every) % n].
  std::vector<double> sample_dts;
  /// Every k-th case (by seed) is Sampled, the others EventDriven; 0: never sampled.
  std::size_t sampled_every = 4;
  /// The cases of seed s with s % sampled_every == 1 are SafeSampled (without teleports: the
  /// guarantee of safe sampling is for runs without the adversary, docs/hybrid.md).
  bool safe_sampled = false;
  /// When non-empty, the case of seed s runs on worlds[s % n] instead of a random world.
  std::vector<abstraction::Workspace> worlds;
  /// When non-empty, formulas are drawn from these instead of at random (still until one is
  /// satisfiable in the world, formula_attempts draws).
  std::vector<logic::Formula> formulas;
  /// Sampled cases draw a reach-avoid or recurrence-avoid task (with a G !c conjunct) with
  /// this probability, so that the unseen-safety-violation finding has cases to count.
  double sampled_safety = 0.6;
  bool numerical_certificate = true;  ///< SUNDIALS confirmation of the used controllers
};

/// The outcome of one case. Properties (must hold in every EventDriven and SafeSampled case
/// that ran; a SafeSampled case also misses no transition):
/// `certified`; `continuous_entered` (the trajectory satisfies φ under the right-continuous
/// reading of the signal); `discrete_continuous_agree` (logic::evaluate on the observed word =
/// continuous_entered). Findings (measured, not required): `continuous_closed` (the verdict
/// with regions as closed sets), and in Sampled cases `unseen_safety_violation`.
struct CaseResult {
  std::uint64_t seed = 0;
  CaseMode mode = CaseMode::EventDriven;
  std::string formula;              ///< as printed by logic::to_string
  std::size_t triangles = 0, regions = 0, holes = 0, teleports = 0;
  std::size_t formula_draws = 0;    ///< formulas drawn until a satisfiable one
  bool skipped = false;             ///< no satisfiable formula within formula_attempts
  /// The world could not be triangulated (abstraction::TriangulationError, a known limit of
  /// mesh refinement with nearly coincident constraint crossings): nothing else ran. Counted
  /// apart, not as a failed property of the checkers; the message is in `failure_note`.
  bool untriangulable = false;
  std::string failure_note;         ///< that message, or the stop reason of a run not accepted
  bool accepted = false;            ///< the supervisor completed the task
  bool supervisor_violated = false; ///< Remark 1 fired
  bool certified = false;           ///< every controller the execution used is certified
  std::size_t controllers = 0;
  bool discrete = false;            ///< logic::evaluate(φ, observed word)
  bool continuous_closed = false;
  bool continuous_entered = false;
  bool discrete_continuous_agree = false;
  double robustness = 0;
  std::size_t crossings = 0, replans = 0, missed_transitions = 0;
  double sample_dt = 0;             ///< the sampling period (0: event-driven)
  bool no_progress = false;         ///< the run stopped at the progress check
  /// Sampled: the actual trajectory violates a safety conjunct of φ (continuous, closed) while
  /// the supervisor never saw it (it did not report a violation).
  bool unseen_safety_violation = false;
  double seconds = 0;
  std::string failure;              ///< why a property failed (empty when none did)
  bool passed() const { return failure.empty(); }
};

/// Runs the case of `seed`; never throws for a bad draw (an internal error is a failure).
CaseResult run_case(std::uint64_t seed, const CampaignOptions& options = {});

/// The world of the case of `seed` (the first draw of run_case), to replay a failing case with
/// the tlmp commands (abstraction::world_to_json).
abstraction::Workspace case_world(std::uint64_t seed, const CampaignOptions& options = {});

/// The safety conjuncts of φ (top-level conjuncts that are syntactic safety formulas).
std::vector<logic::Formula> safety_conjuncts(logic::Formula phi);

}  // namespace tlmp::verify
