#pragma once
// The execution of one plan step (Algorithms 1–2): which certified controller realises it —
// the exit controller towards the next triangle, the terminal controller of a halting goal, or
// the terminal controller first for a U-turn — with the time allowance the progress check
// uses, and the slow-down scaling of ExecutionOptions::slow_down.

#include <cstddef>
#include <map>
#include <optional>

#include "common.hpp"
#include "plan_cursor.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/hybrid/controller.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::hybrid::detail {

/// An exit controller leaves within h0/δ; the run gives up on it (the robot "did not advance")
/// after this multiple of the bound, plus kBoundSlack seconds.
inline constexpr double kExitBoundFactor = 4;
inline constexpr double kBoundSlack = 1;

/// A start closer than this (barycentric units) to the exit edge is a U-turn of the plan: the
/// robot entered by the edge it must leave by.
inline constexpr double kOnExitEdge = 1e-6;

/// The controllers of the triangulation, each built once when a step first needs it.
class ControllerCache {
 public:
  ControllerCache(const abstraction::Triangulation& t, const ControllerOptions& options)
      : t_(&t), options_(options) {}
  const ExitController& exit_controller(TriangleId q, int edge);
  const TerminalController& terminal_controller(TriangleId q);
  /// The edge of step q towards the plan's next triangle (they are neighbours on a plan);
  /// std::logic_error when they are not.
  int exit_edge(TriangleId q, TriangleId next) const;

 private:
  const abstraction::Triangulation* t_;
  ControllerOptions options_;
  std::map<std::size_t, ExitController> exit_controllers_;
  std::map<std::size_t, TerminalController> terminal_controllers_;
};

/// The field acting now on the robot for the current plan step. A U-turn step (the robot is
/// on the edge it must leave by) first runs the terminal controller until the robot is a sixth
/// of the way into the triangle, so that it really visits it; then the exit controller.
struct ActiveController {
  TriangleId triangle;              ///< the plan step's triangle
  AffineField field;
  std::optional<double> switch_at;  ///< end of the U-turn entry phase
  AffineField after;                ///< the exit field after it
  double after_bound = 0;           ///< the exit phase's time allowance
  bool terminal = false;            ///< the halting goal's terminal controller
  double bound_end = kInfinity;     ///< when the robot should have left (or halted)
};

/// The controller of the cursor's step for the robot at x at time t, at full speed.
ActiveController step_controller(const abstraction::Triangulation& t, ControllerCache& controllers,
                                 const PlanCursor& cursor, const Point& x, double time,
                                 double halt_speed);

/// The controller's fields scaled by `speed` in (0, 1]: the same flow lines, traversed
/// 1 / speed times slower, so every time allowance after `time` is divided by speed.
void scale_speed(ActiveController& active, double speed, double time);

/// Time for the terminal controller u = k (c − x) to slow the robot below halt_speed from x
/// (|u| decays as e^{−kt}), doubled, plus slack.
double terminal_time(const TerminalController& c, const Point& x, double halt_speed);

/// The open-loop plan's duration estimate: the exit-time bounds of its steps (laps rounds of a
/// cycle), at least 1; the adversary's default horizon.
double planned_duration(ControllerCache& controllers, const planning::Plan& plan, std::size_t laps);

}  // namespace tlmp::hybrid::detail
