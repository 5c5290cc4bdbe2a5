// The bookkeeping of a run (record.hpp).
#include "record.hpp"

#include <utility>

namespace tlmp::hybrid::detail {

RunRecord::RunRecord(const Point& x0, TriangleId q0) {
  result_.trajectory.samples.push_back({0.0, x0});
  entered_.push_back(q0);
}

void RunRecord::crossing(double t, TriangleId from, TriangleId to) {
  ++result_.crossings;
  result_.trajectory.transitions.push_back({t, from, to, false});
  entered_.push_back(to);
}

void RunRecord::teleport(double t, const Point& x_from, const Point& x_to, TriangleId q_from,
                         TriangleId q_to) {
  result_.trajectory.teleports.push_back({t, x_from, x_to});
  result_.trajectory.samples.push_back({t, x_to});
  if (q_to == q_from) return;
  result_.trajectory.transitions.push_back({t, q_from, q_to, true});
  entered_.push_back(q_to);
}

ExecutionResult RunRecord::finish(const Observations& observations, const PlanCursor* cursor,
                                  const BuchiTracker& tracker, const SimulatorStats& stats) {
  std::vector<logic::Letter> letters;
  for (TriangleId q : entered_) letters.push_back(observations.letter(q));
  logic::LassoWord& word = result_.observed_word;
  if (result_.accepted && cursor && !cursor->plan().halts) {
    result_.trajectory.cycle_from = previous_lap_start_;
    word.prefix = std::move(letters);
    for (const planning::PlanStep& step : cursor->one_cycle_ahead()) {
      word.cycle.push_back(observations.letter(step.triangle));
    }
  } else {
    // The robot stays where it ended: the last label forever.
    word.cycle.push_back(letters.back());
    letters.pop_back();
    word.prefix = std::move(letters);
  }
  result_.final_buchi = tracker.states();
  result_.simulator_stats = stats;
  return std::move(result_);
}

}  // namespace tlmp::hybrid::detail
