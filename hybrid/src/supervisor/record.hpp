#pragma once
// The bookkeeping of a run: the trajectory (samples, transitions, teleports, replans), the
// triangles entered, the start of the last lap, and at the end the observed word and the
// tracked Büchi states of the ExecutionResult.

#include <optional>
#include <string>
#include <vector>

#include "plan_cursor.hpp"
#include "tlmp/hybrid/simulator.hpp"
#include "tlmp/hybrid/supervisor.hpp"
#include "tracking.hpp"

namespace tlmp::hybrid::detail {

class RunRecord {
 public:
  /// The run starts at x0 in q0 at time 0.
  RunRecord(const Point& x0, TriangleId q0);

  ExecutionResult& result() { return result_; }
  const ExecutionResult& result() const { return result_; }
  /// Where the simulator appends its samples.
  std::vector<Sample>* samples() { return &result_.trajectory.samples; }

  /// A crossing into another triangle found by root finding (not a wall).
  void crossing(double t, TriangleId from, TriangleId to);
  /// A jump of the adversary from x_from in q_from to x_to in q_to (perhaps the same triangle).
  void teleport(double t, const Point& x_from, const Point& x_to, TriangleId q_from, TriangleId q_to);
  /// The robot rests at x until t: one sample there.
  void rest(double t, const Point& x) { result_.trajectory.samples.push_back({t, x}); }
  void replan(double t, TriangleId q, automata::StateId s, const std::string& reason) {
    result_.trajectory.replans.push_back({t, q, s, reason});
  }
  /// The robot entered cycle[0] of the current plan at t, so that a run ended after its laps
  /// knows when its last lap began (Trajectory::cycle_from).
  void lap_entry(double t) {
    previous_lap_start_ = lap_start_;
    lap_start_ = t;
  }
  /// A new plan: its laps start afresh.
  void forget_laps() {
    lap_start_.reset();
    previous_lap_start_.reset();
  }
  /// The end: the observed word (an accepted non-halting run: its entered labels and the
  /// plan's cycle from the cursor; otherwise the last label forever), the cycle start, the
  /// tracked states and the simulator's statistics. `cursor` is null when no plan ran.
  ExecutionResult finish(const Observations& observations, const PlanCursor* cursor,
                         const BuchiTracker& tracker, const SimulatorStats& stats);

 private:
  ExecutionResult result_;
  std::vector<TriangleId> entered_;           // every triangle entered, the start first
  std::optional<double> lap_start_;           // the last entry into cycle[0]
  std::optional<double> previous_lap_start_;  // the one before: where the last lap began
};

}  // namespace tlmp::hybrid::detail
