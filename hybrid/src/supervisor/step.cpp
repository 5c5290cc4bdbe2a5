// The execution of one plan step (step.hpp).
#include "step.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tlmp::hybrid::detail {

namespace ab = tlmp::abstraction;
namespace pl = tlmp::planning;

const ExitController& ControllerCache::exit_controller(TriangleId q, int edge) {
  const std::size_t key = 3 * q.index() + static_cast<std::size_t>(edge);
  auto it = exit_controllers_.find(key);
  if (it == exit_controllers_.end()) {
    it = exit_controllers_.emplace(key, make_exit_controller(*t_, q, edge, options_)).first;
  }
  return it->second;
}

const TerminalController& ControllerCache::terminal_controller(TriangleId q) {
  auto it = terminal_controllers_.find(q.index());
  if (it == terminal_controllers_.end()) {
    it = terminal_controllers_.emplace(q.index(), make_terminal_controller(*t_, q, options_)).first;
  }
  return it->second;
}

int ControllerCache::exit_edge(TriangleId q, TriangleId next) const {
  const auto edge = shared_edge(*t_, q, next);
  if (!edge) {
    throw std::logic_error("plan step from triangle " + std::to_string(q.value()) + " to " +
                           std::to_string(next.value()) + ": the triangles are not neighbours");
  }
  return *edge;
}

double terminal_time(const TerminalController& c, const Point& x, double halt_speed) {
  const double speed = c.field(x).norm();
  const double halt = std::max(halt_speed, 1e-300);
  const double decades = std::log(std::max(speed / halt, std::exp(1.0)));
  return 2 * decades / c.gain + kBoundSlack;
}

ActiveController step_controller(const ab::Triangulation& t, ControllerCache& controllers,
                                 const PlanCursor& cursor, const Point& x, double time,
                                 double halt_speed) {
  const TriangleId q = cursor.step().triangle;
  ActiveController active{};
  active.triangle = q;
  if (cursor.at_goal()) {
    const TerminalController& c = controllers.terminal_controller(q);
    active.field = c.field;
    active.terminal = true;
    active.bound_end = time + terminal_time(c, x, halt_speed);
    return active;
  }
  const int edge = controllers.exit_edge(q, cursor.next()->triangle);
  const ExitController& exit = controllers.exit_controller(q, edge);
  const double bound = kExitBoundFactor * exit.exit_time_bound() + kBoundSlack;
  if (barycentric(t, q, edge, x) < kOnExitEdge) {
    // λ_e(x(t)) = 1/3 − (1/3 − λ_e(x0)) e^{−kt} under u = k (c − x): 1/6 after ln 2 / k.
    const TerminalController& entry = controllers.terminal_controller(q);
    active.field = entry.field;
    active.switch_at = time + std::log(2.0) / entry.gain;
    active.after = exit.field;
    active.after_bound = bound;
    active.bound_end = kInfinity;
    return active;
  }
  active.field = exit.field;
  active.bound_end = time + bound;
  return active;
}

void scale_speed(ActiveController& active, double speed, double time) {
  active.field.F *= speed;
  active.field.g *= speed;
  active.after.F *= speed;
  active.after.g *= speed;
  active.after_bound /= speed;
  if (active.switch_at) active.switch_at = time + (*active.switch_at - time) / speed;
  if (active.bound_end != kInfinity) active.bound_end = time + (active.bound_end - time) / speed;
}

double planned_duration(ControllerCache& controllers, const pl::Plan& plan, std::size_t laps) {
  PlanCursor cursor(plan);
  double total = 0;
  std::size_t steps = cursor.plan().prefix.size();
  if (!cursor.plan().halts) steps += laps * cursor.plan().cycle.size();
  for (std::size_t k = 0; k < steps && !cursor.at_goal(); ++k) {
    const TriangleId q = cursor.step().triangle;
    total += controllers.exit_controller(q, controllers.exit_edge(q, cursor.next()->triangle)).exit_time_bound();
    cursor.advance();
  }
  return std::max(total, 1.0);
}

}  // namespace tlmp::hybrid::detail
