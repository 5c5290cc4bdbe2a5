// The execution of the active plan step (Algorithms 1–2): the simulator runs its controller
// up to the next event, and the events due at an instant — the end of a U-turn phase, a
// teleport, a sample instant, the controller's time bound — are handled; see execution.hpp.
#include <algorithm>
#include <cmath>

#include "execution.hpp"

namespace tlmp::hybrid::detail {

/// One simulator run of the active controller up to t_end (or the first crossing, in the
/// event-driven mode). Under sampled supervision the controller's field goes on acting after
/// the robot has left the controller's triangle (the supervisor has not noticed yet), but as
/// the input u(t) ∈ U of (1): saturated at u_max, held for output_dt at a time (outside its
/// triangle the affine field is no longer bounded by its vertex velocities).
void Execution::simulate_until(double t_end) {
  x_ = clamp_into(tri_, q_, x_);
  AffineField field = active_.field;
  bool stop_at_crossing = true;
  if (safe_sampling() && q_ != active_.triangle) {
    hold_in_successor(t_end);
    return;
  }
  if (!event_driven_ && q_ != active_.triangle) {
    field = saturated_hold(active_.field, x_);
    t_end = std::min(t_end, t_ + options_.simulator.output_dt);
    stop_at_crossing = false;
  }
  const RunResult r = simulator_.run(field, t_, x_, q_, t_end, stop_at_crossing, record_->samples());
  for (const Crossing& c : r.crossings) {
    if (!c.to) continue;  // a wall: the robot stops there (HitWall below)
    record_->crossing(c.t, c.from, *c.to);
    samples_.count_crossing();
  }
  t_ = r.t;
  q_ = r.triangle;
  x_ = r.reason == StopReason::HitWall ? clamp_into(tri_, q_, r.x) : r.x;
  switch (r.reason) {
    case StopReason::Crossed:
      // Sampled: the robot left the controller's triangle unseen; it goes on next time.
      if (event_driven_) {
        samples_.seen_now();
        see_transition(samples_.crossing_reason());
        samples_.forget_crossings();
      }
      return;
    case StopReason::HitWall:
      come_to_rest(false);
      return;
    case StopReason::Converged:
      come_to_rest(active_.terminal && q_ == active_.triangle);
      return;
    case StopReason::ReachedTime:
      handle_instant();
      return;
  }
}

/// Safe sampling: beyond its triangle the step's field is the terminal field u = k (c − x) of
/// the triangle the robot is in (the planned successor), which keeps it there until the next
/// sample shows it to the supervisor (docs/hybrid.md, "Safe sampled supervision"). The flow is
/// known in closed form, x(t) = c + (x − c) e^{−k s (t − t0)} (s the speed factor), so it is
/// written out at output_dt instead of integrated; it stays in the triangle (a convex
/// combination of x and c) and crosses nothing.
void Execution::hold_in_successor(double t_end) {
  const TerminalController& hold = controllers_.terminal_controller(q_);
  const double rate = hold.gain * speed_;
  const Point x0 = x_;
  const double t0 = t_;
  const double dt = options_.simulator.output_dt;
  const auto at = [&](double t) -> Point { return hold.centroid + (x0 - hold.centroid) * std::exp(-rate * (t - t0)); };
  for (double t = t0 + dt; t < t_end; t += dt) record_->rest(t, at(t));
  t_ = t_end;
  x_ = at(t_end);
  record_->rest(t_, x_);
  handle_instant();
}

/// The constant field u(x) saturated at u_max.
AffineField Execution::saturated_hold(const AffineField& field, const Point& x) const {
  AffineField hold;
  const Point u = field(x);
  const double speed = u.norm();
  const double u_max = options_.controllers.u_max;
  hold.g = speed > u_max ? Point(u * (u_max / speed)) : u;
  return hold;
}

/// The robot stopped moving: halted by the terminal controller, or at a wall or an
/// equilibrium of a field acting outside its triangle (sampled supervision).
void Execution::come_to_rest(bool halted) {
  resting_ = true;
  halted_ = halted;
  if (!halted && event_driven_) robot_stopped();
}

void Execution::rest_until(double t_next) {
  if (t_next > t_) {
    t_ = t_next;
    record_->rest(t_, x_);
  }
}

/// Everything due at t_: the end of a U-turn phase, a teleport, a sample instant, the
/// controller's time bound.
void Execution::handle_instant() {
  if (active_.switch_at && reached(t_, *active_.switch_at)) {
    active_.field = active_.after;
    active_.switch_at.reset();
    active_.bound_end = t_ + active_.after_bound;
  }
  while (!done_ && teleport_pending() && reached(t_, adversary_.next_time())) teleport();
  if (done_) return;
  if (safe_sampling()) samples_.catch_up(t_, options_.sample_dt);
  if (!event_driven_ && reached(t_, samples_.next_sample_time(options_.sample_dt))) {
    supervise_sample();
    if (done_) return;
  }
  if (event_driven_ && !resting_ && reached(t_, active_.bound_end)) {
    if (active_.terminal) {
      // u = k (c − x) keeps the robot in the goal triangle: it has halted there, up to
      // numerics, even if the speed is not yet below halt_speed.
      record_->result().notes.push_back("the terminal controller had not slowed below halt_speed by t = " +
                                        describe_time(t_) + "; the robot is taken as halted");
      come_to_rest(true);
    } else {
      robot_stopped();
    }
  }
}

/// The current plan step's controller from the robot's position now, its field scaled by
/// speed_ (slow_down).
void Execution::start_step() {
  resting_ = false;
  halted_ = false;
  active_ = step_controller(tri_, controllers_, *cursor_, x_, t_, options_.simulator.halt_speed);
  if (speed_ != 1) scale_speed(active_, speed_, t_);
}

/// Remembers when the robot entered cycle[0] of the current plan (Trajectory::cycle_from).
void Execution::note_cycle_entry() {
  if (cursor_->at_cycle_start()) record_->lap_entry(t_);
}

}  // namespace tlmp::hybrid::detail
