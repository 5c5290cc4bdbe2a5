// The event loop of Algorithm 3 (and of the open loop, Algorithms 1–2) and the end of a run;
// see execution.hpp.
#include "execution.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

namespace tlmp::hybrid::detail {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace pl = tlmp::planning;
using Clock = std::chrono::steady_clock;

Execution::Execution(const ab::Triangulation& t, const au::Buchi& b, const pl::Planner& planner,
                     const Point& x0, const ExecutionOptions& options, bool supervised)
    : tri_(t),
      buchi_(b),
      planner_(planner),
      options_(options),
      supervised_(supervised),
      event_driven_(!supervised || options.mode == SupervisionMode::EventDriven),
      observations_(t, b),
      simulator_(t, options.simulator),
      controllers_(t, options.controllers),
      x_(x0) {
  const auto location = t.locate(x0);
  if (!location.triangle) {
    throw std::invalid_argument("the start point " + describe(x0) + " is not in the free space");
  }
  q_ = *location.triangle;
  seen_ = q_;
  tracker_.emplace(b, observations_.valuation(q_));
}

void Execution::set_adversary(const AdversaryOptions& adversary) {
  adversary_ = Adversary(tri_, q_, adversary, [&] {
    return planner_.plan().satisfiable ? planned_duration(controllers_, planner_.plan(), options_.laps)
                                       : 0.0;
  });
}

ExecutionResult Execution::run() {
  const auto start = Clock::now();
  record_.emplace(x_, q_);
  const pl::Plan& plan = planner_.plan();
  if (!plan.satisfiable) {
    stop(plan.diagnosis ? "no plan: " + plan.diagnosis->message : std::string("no plan"));
  } else {
    if (first_triangle(plan) != q_) {
      throw std::invalid_argument("the start point " + describe(x_) + " is in triangle " +
                                  std::to_string(q_.value()) +
                                  ", but the planner's plan starts in triangle " +
                                  std::to_string(first_triangle(plan)->value()) +
                                  " (plan from the same start point)");
    }
    cursor_.emplace(plan);
    progress_budget_ = progress_budget(plan);
    note_cycle_entry();
    start_step();
    loop();
  }
  ExecutionResult result =
      record_->finish(observations_, cursor_ ? &*cursor_ : nullptr, *tracker_, simulator_.stats());
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

void Execution::loop() {
  ExecutionResult& result = record_->result();
  for (std::size_t iteration = 0; !done_; ++iteration) {
    if (iteration >= kMaxIterations) {
      stop("iteration limit reached (" + std::to_string(kMaxIterations) + " events)");
      return;
    }
    if (goal_reached() && !teleport_pending()) {
      result.accepted = true;
      stop(cursor_->plan().halts ? "halted in the goal triangle"
                                 : std::to_string(result.laps_completed) + " laps completed");
      return;
    }
    if (t_ - last_progress_ > progress_budget_ && !goal_reached()) {
      record_->result().no_progress = true;
      stop("no progress: no lap completed and the goal not reached in " + describe_time(t_ - last_progress_) +
           " s, " + std::to_string(options_.progress_repeats) + " times the plan's duration estimate");
      return;
    }
    if (reached(t_, options_.max_time)) {
      stop("max_time reached (" + describe_time(options_.max_time) + " s)");
      return;
    }
    const double t_teleport = teleport_pending() ? adversary_.next_time() : kInfinity;
    const double t_sample = sample_time();
    if (resting_) {
      // Halted at the goal, or stopped: nothing moves until the next event.
      const double t_next = std::min({t_teleport, t_sample, options_.max_time});
      if (!std::isfinite(t_next)) {
        stop("the robot stopped and nothing can move it");
        return;
      }
      rest_until(t_next);
      handle_instant();
      continue;
    }
    // The time bound is the event-driven supervisor's progress check; the sampled one only
    // looks at sample instants.
    const double t_bound = event_driven_ ? active_.bound_end : kInfinity;
    const double t_end = std::min({t_teleport, t_sample, active_.switch_at.value_or(kInfinity),
                                   t_bound, options_.max_time});
    if (reached(t_, t_end)) {
      handle_instant();
      continue;
    }
    simulate_until(t_end);
  }
}

/// ExecutionOptions::progress_repeats: the time a lap of the plan (or the halting plan) may
/// take — progress_repeats times its exit-time bounds, plus a sample period per step when
/// sampled (a step of safe sampling lasts until the sample after its crossing).
double Execution::progress_budget(const pl::Plan& plan) {
  if (options_.progress_repeats == 0 || !supervised_) return kInfinity;
  double duration = planned_duration(controllers_, plan, 1);
  if (!event_driven_) {
    duration += static_cast<double>(plan.prefix.size() + plan.cycle.size()) * options_.sample_dt;
  }
  return static_cast<double>(options_.progress_repeats) * duration;
}

/// The next sample instant the loop must stop at. Safe sampling skips the instants at which
/// the robot is still moving in its step's triangle: such a sample shows the supervisor
/// nothing new (T(x) is the triangle it last saw), so the step runs on to its crossing without
/// restarting the integrator, as in the event-driven mode.
double Execution::sample_time() {
  if (event_driven_) return kInfinity;
  if (safe_sampling()) {
    if (q_ == active_.triangle && q_ == seen_ && !resting_) return kInfinity;
    samples_.catch_up(t_, options_.sample_dt);
  }
  return samples_.next_sample_time(options_.sample_dt);
}

bool Execution::goal_reached() const {
  if (!cursor_) return false;
  if (cursor_->plan().halts) return halted_ && cursor_->at_goal() && q_ == cursor_->step().triangle;
  return at_lap_boundary_ && record_->result().laps_completed >= options_.laps;
}

void Execution::stop(std::string reason) {
  done_ = true;
  record_->result().stop_reason = std::move(reason);
}

}  // namespace tlmp::hybrid::detail
