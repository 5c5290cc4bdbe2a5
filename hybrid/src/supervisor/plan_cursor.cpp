// A position on the plan the robot follows (plan_cursor.hpp).
#include "plan_cursor.hpp"

#include <stdexcept>
#include <utility>

namespace tlmp::hybrid::detail {

namespace pl = tlmp::planning;

PlanCursor::PlanCursor(pl::Plan plan) : plan_(std::move(plan)) {
  if (plan_.halts && plan_.prefix.empty()) plan_.prefix = plan_.cycle;
  if (plan_.prefix.empty() && plan_.cycle.empty()) throw std::logic_error("PlanCursor: an empty plan");
}

std::optional<pl::PlanStep> PlanCursor::next() const {
  if (at_goal()) return std::nullopt;
  return at(index_ + 1);
}

bool PlanCursor::advance() {
  ++index_;
  const std::size_t p = plan_.prefix.size();
  return !plan_.halts && index_ > p && (index_ - p) % plan_.cycle.size() == 0;
}

bool PlanCursor::at_cycle_start() const {
  const std::size_t p = plan_.prefix.size();
  return !plan_.halts && index_ >= p && (index_ - p) % plan_.cycle.size() == 0;
}

std::vector<pl::PlanStep> PlanCursor::one_cycle_ahead() const {
  std::vector<pl::PlanStep> steps;
  for (std::size_t k = 1; k <= plan_.cycle.size(); ++k) steps.push_back(at(index_ + k));
  return steps;
}

const pl::PlanStep& PlanCursor::at(std::size_t i) const {
  const std::size_t p = plan_.prefix.size();
  if (i < p) return plan_.prefix[i];
  if (plan_.halts) return plan_.prefix.back();
  return plan_.cycle[(i - p) % plan_.cycle.size()];
}

std::optional<abstraction::TriangleId> first_triangle(const pl::Plan& plan) {
  if (!plan.prefix.empty()) return plan.prefix.front().triangle;
  if (!plan.cycle.empty()) return plan.cycle.front().triangle;
  return std::nullopt;
}

}  // namespace tlmp::hybrid::detail
