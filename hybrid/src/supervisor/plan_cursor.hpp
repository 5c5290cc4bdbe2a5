#pragma once
// A position on the plan the robot follows (Algorithm 3 walks the run prefix, cycle, cycle, …).

#include <cstddef>
#include <optional>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::hybrid::detail {

/// A position on a plan's run prefix…, cycle, cycle, … (a halting plan ends at its goal, the
/// last prefix step).
class PlanCursor {
 public:
  /// Throws std::logic_error for a plan without steps.
  explicit PlanCursor(planning::Plan plan);
  const planning::Plan& plan() const { return plan_; }
  const planning::PlanStep& step() const { return at(index_); }
  /// The halting plan's goal: the terminal controller's step.
  bool at_goal() const { return plan_.halts && index_ + 1 >= plan_.prefix.size(); }
  std::optional<planning::PlanStep> next() const;
  /// Moves on; true when the move re-enters cycle[0] after a whole cycle (a lap).
  bool advance();
  /// The current step is cycle[0] of a non-halting plan (a lap begins here).
  bool at_cycle_start() const;
  /// The steps after the current one, for one cycle's length (the observed word's cycle).
  std::vector<planning::PlanStep> one_cycle_ahead() const;

 private:
  const planning::PlanStep& at(std::size_t i) const;
  planning::Plan plan_;
  std::size_t index_ = 0;
};

/// The first triangle of a plan (the one it starts in).
std::optional<abstraction::TriangleId> first_triangle(const planning::Plan& plan);

}  // namespace tlmp::hybrid::detail
