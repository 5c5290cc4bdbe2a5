#pragma once
// One run of the hybrid controller: the open loop (Algorithms 1–2) or the supervisor
// (Algorithm 3 with Remark 1) against the adversary of Definition 1. Its members are defined
// in three files, one per subsystem:
//   execution.cpp    the event loop of Algorithm 3 and the end of the run
//   monitoring.cpp   the execution of the active step's controller and its events
//   supervision.cpp  what the supervisor does with a transition it sees: advance, or
//                    diverge (violation check and replanning), and the adversary's jumps

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "adversary.hpp"
#include "common.hpp"
#include "plan_cursor.hpp"
#include "record.hpp"
#include "sampled.hpp"
#include "step.hpp"
#include "tlmp/hybrid/simulator.hpp"
#include "tlmp/hybrid/supervisor.hpp"
#include "tracking.hpp"

namespace tlmp::hybrid::detail {

/// Hang guard on the event loop (every iteration consumes an event or simulates).
inline constexpr std::size_t kMaxIterations = 10'000'000;

/// ExecutionOptions::slow_down halves the speed at most six times.
inline constexpr double kMinSpeedFactor = 1.0 / 64;

/// One run, used once: construct, set_adversary (closed loop), run. The event loop runs the
/// current plan step's controller until the next event — a crossing found by root finding
/// (event-driven supervision), the next sample instant (sampled supervision), a teleport, the
/// end of a controller phase, or the controller's time bound. `supervised` false is the open
/// loop: a divergence ends it.
class Execution {
 public:
  /// Throws std::invalid_argument when x0 is outside the free space. The references must
  /// outlive the execution.
  Execution(const abstraction::Triangulation& t, const automata::Buchi& b,
            const planning::Planner& planner, const Point& x0, const ExecutionOptions& options,
            bool supervised);

  /// The adversary's jumps (closed loop only); validates the options and the script.
  void set_adversary(const AdversaryOptions& adversary);

  ExecutionResult run();

 private:
  // execution.cpp: the event loop.
  void loop();
  bool goal_reached() const;
  double progress_budget(const planning::Plan& plan);
  double sample_time();
  void stop(std::string reason);

  // monitoring.cpp: the active controller and its events.
  void simulate_until(double t_end);
  void hold_in_successor(double t_end);
  AffineField saturated_hold(const AffineField& field, const Point& x) const;
  void come_to_rest(bool halted);
  void rest_until(double t_next);
  void handle_instant();
  void start_step();
  void note_cycle_entry();
  bool safe_sampling() const { return !event_driven_ && options_.sampling == Sampling::Safe; }

  // supervision.cpp: the supervisor (Algorithm 3) and the adversary.
  void supervise_sample();
  void see_transition(const std::string& reason);
  void robot_stopped();
  void diverge(const std::string& reason);
  void replan(const std::string& reason);
  void adapt_speed(automata::StateId s);
  bool progress_stalled();
  bool teleport_pending() const { return adversary_.pending(options_.max_time); }
  bool harmless_target(TriangleId q) const;
  void teleport();

  const abstraction::Triangulation& tri_;
  const automata::Buchi& buchi_;
  const planning::Planner& planner_;
  ExecutionOptions options_;
  bool supervised_;
  bool event_driven_;
  Observations observations_;
  Simulator simulator_;
  ControllerCache controllers_;

  std::optional<RunRecord> record_;
  double t_ = 0;
  Point x_;
  TriangleId q_;     // T(x), the triangle the robot is in
  TriangleId seen_;  // the triangle the supervisor last saw it in
  std::optional<BuchiTracker> tracker_;
  std::optional<PlanCursor> cursor_;
  ActiveController active_;
  bool resting_ = false;
  bool halted_ = false;
  double speed_ = 1;  ///< the factor on the steps' fields (slow_down)
  std::optional<automata::StateId> last_replan_state_;
  bool at_lap_boundary_ = false;
  bool done_ = false;
  SampleCounter samples_;
  // The progress check (ExecutionOptions::progress_repeats): how often each product state —
  // T(x) with the tracked Büchi states — was seen since the last accepting one, and the
  // replans at the slow-down floor since the last accepting one.
  std::map<std::pair<std::size_t, std::vector<std::uint32_t>>, std::size_t> visits_;
  std::size_t floor_replans_ = 0;
  // When a lap was last completed (or the run began, or the adversary last jumped), and the
  // time allowed until the next one.
  double last_progress_ = 0;
  double progress_budget_ = kInfinity;
  Adversary adversary_;
};

}  // namespace tlmp::hybrid::detail
