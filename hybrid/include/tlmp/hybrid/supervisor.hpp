#pragma once
/// \file
/// The open-loop hybrid controller (paper Algorithms 1–2) and the closed-loop supervisor
/// (Algorithm 3 with Remark 1) under the adversary of Definition 1, on the continuous
/// dynamics x' = u of Sec. II simulated by the Simulator.
///
/// A plan step (q, s) → (q', s') is realised by the exit controller of q for the edge shared
/// with q'; a halting cycle by the terminal controller of the final triangle. The supervisor
/// tracks the Büchi automaton from the labels actually observed along the trajectory (the
/// set of states B can be in after reading them — line 12's rule keeps one state of that set),
/// declares a violation when no tracked state can still accept from the current triangle
/// (Remark 1, through the policy), and otherwise replans from (T(x), s) with the policy
/// (never redoing what is already satisfied). The trajectory file TRAJ.json of a run:
/// trajectory_file.hpp.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tlmp/abstraction/svg.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/hybrid/controller.hpp"
#include "tlmp/hybrid/simulator.hpp"
#include "tlmp/logic/semantics.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::hybrid {

/// A jump of the robot made by the adversary (Definition 1).
struct Teleport {
  double t = 0;
  Point from = Point::Zero();
  Point to = Point::Zero();
};

/// A discrete transition of the trajectory: the robot entered triangle `to` from `from`
/// (by a crossing found by root finding, or by a teleport).
struct Transition {
  double t = 0;
  TriangleId from;
  TriangleId to;
  bool teleport = false;
};

/// A replanning event (Algorithm 3, line 15): from triangle and Büchi state at time t.
struct Replan {
  double t = 0;
  TriangleId triangle;
  automata::StateId buchi;
  /// "teleport", "missed transition", "unexpected triangle", or "robot stopped" (it hit a wall,
  /// came to rest, or did not leave its triangle within the controller's time bound)
  std::string reason;
};

struct Trajectory {
  std::vector<Sample> samples;          ///< every output_dt, every crossing, every teleport
  std::vector<Transition> transitions;
  std::vector<Teleport> teleports;
  std::vector<Replan> replans;
  /// For an accepted run of a non-halting plan (ended after its laps): the time its last lap
  /// began, the robot entering the cycle's first triangle. The infinite run the plan stands
  /// for is the trajectory up to the end with [cycle_from, end) repeated forever, as the
  /// observed word's cycle is that lap's labels; nothing for a halting or unfinished run (the
  /// final state is held).
  std::optional<double> cycle_from;
};

enum class SupervisionMode {
  EventDriven,  ///< the supervisor sees every crossing (root finding): nothing is missed
  Sampled,      ///< the supervisor sees the position only every sample_dt (paper Fig. 1)
};

/// The adversary of Definition 1: `teleports` jumps at random instants within the first
/// `horizon` seconds, to random points of the free space (uniform by area, in x0's connected
/// component) that do not falsify the specification (checked on the product: some tracked
/// Büchi state can still accept from the target triangle); reproducible by `seed`. Or a
/// scripted list of (time, target) jumps.
struct AdversaryOptions {
  std::size_t teleports = 0;
  std::uint64_t seed = 0;
  double horizon = 0;  ///< 0: the open-loop plan's duration estimate (sum of exit-time bounds)
  struct Scripted {
    double t = 0;
    Point to = Point::Zero();
  };
  std::vector<Scripted> script;  ///< when non-empty, used instead of random jumps
};

/// What the robot runs between two samples of the Sampled mode.
enum class Sampling {
  /// The paper's Fig. 1: each step's exit controller at full speed; after a crossing its field
  /// goes on acting, saturated at u_max, until the next sample — transitions can be missed.
  Plain,
  /// A step's controller is the exit field of its triangle q and, beyond the exit edge, the
  /// terminal field of the triangle the robot is then in (the planned successor q'): the
  /// robot crosses at most the one edge from q to q' between two samples and is in q' (or
  /// still in q) at the next one, where the supervisor sees the crossing. An unseen teleport
  /// likewise leaves the robot in its target triangle until the next sample. No transition is
  /// missed, so the supervisor tracks the Büchi state exactly and the plan's word is kept; only
  /// its timing changes (a step lasts until the sample after the crossing; docs/hybrid.md,
  /// "Safe sampled supervision").
  Safe,
};

struct ExecutionOptions {
  SupervisionMode mode = SupervisionMode::EventDriven;
  double sample_dt = 0.5;    ///< Sampled mode only; must be > 0
  std::size_t laps = 1;      ///< rounds of a non-halting cycle before stopping
  ControllerOptions controllers;
  SimulatorOptions simulator;
  double max_time = 1e5;     ///< bound on simulated time: beyond it the run stops, not accepted
  std::size_t max_replans = 10'000;
  /// Sampled mode only (not in the paper's Algorithm 3, so off by default). When a replan
  /// continues from the same Büchi state as the replan before it (nothing of φ was seen done
  /// in between), the following steps run at half the speed of the previous ones, down to
  /// 1/64; a replan from another Büchi state restores full speed. Scaling a controller's field
  /// by a factor in (0, 1] keeps its certificate: the same flow lines, so the same exit facet
  /// and invariance, with the exit-time bound divided by the factor and |u| only smaller. A
  /// slower robot stays longer in each triangle, so the samples see it in a small region
  /// instead of crossing it unseen on every pass (docs/hybrid.md, "Limitation").
  bool slow_down = false;
  /// Sampled mode only: plain (the paper's Fig. 1) or safe sampling.
  Sampling sampling = Sampling::Plain;
  /// Closed loop only. Progress check: the run stops (stop_reason "no progress: …",
  /// no_progress, not accepted) when the supervisor sees the same product state — T(x) with
  /// the tracked Büchi states — for the progress_repeats-th time since it last saw an
  /// accepting one (it goes round in circles; a plan's run visits each product state once
  /// between accepting visits), or when progress_repeats replans since it last saw one left
  /// ExecutionOptions::slow_down's speed factor at its floor, or when no lap is completed
  /// (nor the halting goal reached) within progress_repeats times the first plan's duration
  /// estimate for one lap (its exit-time bounds, plus one sample_dt per step when sampled)
  /// since the start, the last lap or the adversary's last jump. 0: no check (the run goes on
  /// to max_time or max_replans).
  std::size_t progress_repeats = 0;
};

struct ExecutionResult {
  Trajectory trajectory;
  bool accepted = false;   ///< the plan's goal reached (halted, or `laps` cycles done) with no violation
  bool violated = false;   ///< Remark 1: the observed labels already falsify φ
  std::string stop_reason; ///< why the run ended, one phrase
  std::size_t crossings = 0;
  std::size_t divergences = 0;          ///< supervision instants where T(x) was not the expected triangle
  /// Sampled: transitions (crossings, and teleports into another triangle) the supervisor did
  /// not see — it sees at most one per sample instant, from its last seen triangle to T(x).
  std::size_t missed_transitions = 0;
  std::size_t laps_completed = 0;
  /// The smallest speed factor ExecutionOptions::slow_down used (1: none).
  double min_speed_factor = 1;
  /// The run stopped because it made no progress (ExecutionOptions::progress_repeats).
  bool no_progress = false;
  std::vector<automata::StateId> final_buchi;  ///< the tracked Büchi states at the end
  /// The observed label word: the label set of each triangle the robot actually entered, in
  /// order (the start triangle first; crossings and teleports; in the sampled mode also those
  /// the supervisor missed), the last one repeated forever when the robot halts or the run stops
  /// early (after `laps` laps: the plan's cycle from there).
  logic::LassoWord observed_word;
  SimulatorStats simulator_stats;
  double seconds = 0;  ///< wall-clock time of the execution
  /// Remarks on the run, one sentence each (e.g. a random teleport skipped because no target
  /// that keeps φ satisfiable was found).
  std::vector<std::string> notes;
};

/// Algorithms 1–2: planner.plan() (which must start in T(x0)) realised by controllers without
/// supervision and without adversary: each step by the exit controller of its triangle towards
/// the next one, switched at the crossing found by root finding, then the terminal controller
/// of a halting plan's goal until the robot halts, or `laps` rounds of a recurrence cycle. A
/// crossing into another triangle than planned ends the run (divergences = 1, not accepted).
/// A step that must leave by the edge it entered (a U-turn of the plan) first runs the terminal
/// controller for ln 2 / k, so that the robot really enters the triangle. options.mode and
/// sample_dt are not used. Throws std::invalid_argument for bad options or x0.
ExecutionResult run_open_loop(const abstraction::Triangulation& t, const automata::Buchi& b,
                              const planning::Planner& planner, const Point& x0,
                              const ExecutionOptions& options = {});

/// Algorithm 3 with Remark 1, against the adversary. The supervisor tracks the Büchi states
/// consistent with the labels it has seen; at each transition it sees (every crossing, or one
/// jump per sample instant) it advances along the plan or — a divergence — declares a violation
/// when no tracked state can accept from T(x) (Planner::can_accept), else replans from
/// (T(x), s) for the tracked state of least cost-to-go. Between samples the current field goes
/// on acting after the robot left its triangle, saturated at u_max; a wall stops the robot. The
/// adversary's jumps are transitions like crossings; after the goal is reached the robot waits
/// for the remaining ones. Ends accepted (halted in the goal / `laps` laps, and no jump
/// pending), violated, or at max_time / max_replans. Throws std::invalid_argument for bad
/// options (sample_dt ≤ 0, laps 0, horizon < 0, a scripted jump at a negative time or to a
/// target outside x0's part of the free space, x0 outside the free space or not where the
/// planner's plan starts).
ExecutionResult run_closed_loop(const abstraction::Triangulation& t, const automata::Buchi& b,
                                const planning::Planner& planner, const Point& x0,
                                const ExecutionOptions& options = {},
                                const AdversaryOptions& adversary = {});

/// The trajectory as SVG overlays for abstraction::draw_svg, like the paper's Fig. 1: the
/// continuous path (one polyline between teleports), each teleport as a dashed jump, and a
/// circle at every replan (divergence) and at every teleport target.
std::vector<abstraction::SvgPolyline> trajectory_overlays(const ExecutionResult& result);

}  // namespace tlmp::hybrid
