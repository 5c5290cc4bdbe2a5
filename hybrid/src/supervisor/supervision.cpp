// The supervisor of Algorithm 3: what it does with a transition it sees — advance along the
// plan, or a divergence (lines 10–16): Remark 1's violation check and the replanning of line
// 15 — at every crossing (event-driven) or sample instant (sampled), and the adversary's jumps
// (Definition 1), which are transitions like crossings; see execution.hpp.
#include <algorithm>
#include <utility>

#include "execution.hpp"
#include "replanning.hpp"

namespace tlmp::hybrid::detail {

namespace au = tlmp::automata;
namespace pl = tlmp::planning;

/// Sampled supervision: the position is seen now, and only now.
void Execution::supervise_sample() {
  const bool moved = q_ != seen_;
  const SampleView view = samples_.take_sample(moved);
  record_->result().missed_transitions += view.missed;
  if (moved) {
    see_transition(view.reason);
  } else if (resting_ && !halted_) {
    robot_stopped();
  }
}

/// The supervisor sees the robot in q_ ≠ seen_ (a crossing, a teleport, or a sample).
void Execution::see_transition(const std::string& reason) {
  seen_ = q_;
  tracker_->read(observations_.valuation(q_));
  if (progress_stalled()) return;
  const auto next = cursor_->next();
  if (next && next->triangle == q_) {
    at_lap_boundary_ = cursor_->advance();
    if (at_lap_boundary_) {
      ++record_->result().laps_completed;
      last_progress_ = t_;
    }
    note_cycle_entry();
    start_step();
    return;
  }
  diverge(reason);
}

/// The robot did not leave its triangle as planned (a wall, a stop, the time bound).
void Execution::robot_stopped() {
  if (progress_stalled()) return;
  diverge("robot stopped");
}

/// ExecutionOptions::progress_repeats: counts the product state seen now, and stops the run
/// when it has come round too often since the last accepting one.
bool Execution::progress_stalled() {
  const std::size_t limit = options_.progress_repeats;
  if (limit == 0 || !supervised_) return false;
  const std::vector<au::StateId>& tracked = tracker_->states();
  if (std::any_of(tracked.begin(), tracked.end(), [&](au::StateId s) { return buchi_.is_accepting(s); })) {
    visits_.clear();
    floor_replans_ = 0;
    return false;
  }
  std::vector<std::uint32_t> key;
  for (au::StateId s : tracked) key.push_back(s.value());
  std::sort(key.begin(), key.end());
  const std::size_t seen = ++visits_[{q_.index(), std::move(key)}];
  if (seen < limit) return false;
  record_->result().no_progress = true;
  stop("no progress: triangle " + std::to_string(q_.value()) + " seen " + std::to_string(seen) +
       " times with the same Büchi states and no accepting state in between");
  return true;
}

/// Algorithm 3 lines 10–16: T(x) is not the expected triangle.
void Execution::diverge(const std::string& reason) {
  ++record_->result().divergences;
  if (!supervised_) {
    stop("left the plan in triangle " + std::to_string(q_.value()) + " (" + reason +
         "): the open loop does not replan");
    return;
  }
  replan(reason);
}

/// Remark 1 and Algorithm 3 line 15: a violation when no tracked state can accept from
/// T(x); otherwise the plan from (T(x), s) for the cheapest tracked state s.
void Execution::replan(const std::string& reason) {
  const Point x = point_in(tri_, q_, x_);
  std::optional<Continuation> best = cheapest_continuation(tri_, planner_, tracker_->states(), q_, x);
  ExecutionResult& result = record_->result();
  if (!best) {
    result.violated = true;
    stop("violated: no accepting continuation from triangle " + std::to_string(q_.value()) +
         " after the labels observed (Remark 1)");
    return;
  }
  if (result.trajectory.replans.size() >= options_.max_replans) {
    stop("max_replans reached (" + std::to_string(options_.max_replans) + ")");
    return;
  }
  const au::StateId s = best->buchi;
  pl::Plan plan = continuation_plan(planner_, std::move(*best), q_, x);
  record_->replan(t_, q_, s, reason);
  if (options_.slow_down) {
    adapt_speed(s);
    if (done_) return;
  }
  cursor_.emplace(std::move(plan));
  at_lap_boundary_ = false;
  record_->forget_laps();
  note_cycle_entry();
  start_step();
}

/// ExecutionOptions::slow_down: half speed after a replan from the Büchi state of the replan
/// before it, full speed after one from another state.
void Execution::adapt_speed(au::StateId s) {
  speed_ = last_replan_state_ == s ? std::max(speed_ / 2, kMinSpeedFactor) : 1.0;
  last_replan_state_ = s;
  ExecutionResult& result = record_->result();
  result.min_speed_factor = std::min(result.min_speed_factor, speed_);
  if (speed_ == kMinSpeedFactor) ++floor_replans_;
  if (options_.progress_repeats != 0 && floor_replans_ >= options_.progress_repeats) {
    result.no_progress = true;
    stop("no progress: " + std::to_string(floor_replans_) +
         " replans at the floor speed factor (1/64) with no accepting state in between");
  }
}

/// Whether jumping into q keeps φ satisfiable for the tracked states (Definition 1 (iii)).
bool Execution::harmless_target(TriangleId q) const {
  BuchiTracker trial = *tracker_;
  if (q != q_) trial.read(observations_.valuation(q));
  for (au::StateId s : trial.states()) {
    if (planner_.can_accept(q, s)) return true;
  }
  return false;
}

/// The adversary's next jump, now: a transition like a crossing, seen at once by the
/// event-driven supervisor, at the next sample by the sampled one.
void Execution::teleport() {
  const ScheduledTeleport jump = adversary_.take();
  const std::optional<Point> target =
      jump.to ? jump.to : adversary_.random_target([this](TriangleId q) { return harmless_target(q); });
  if (!target) {
    record_->result().notes.push_back("teleport at t = " + describe_time(t_) + " skipped: no target keeping " +
                                      "the specification satisfiable in " +
                                      std::to_string(Adversary::kTargetAttempts) + " random draws");
    return;
  }
  const Point from = x_;
  x_ = *target;
  // The adversary, not the robot, moved: the progress check counts afresh.
  visits_.clear();
  last_progress_ = t_;
  const TriangleId to = *tri_.locate(x_).triangle;
  record_->teleport(t_, from, x_, q_, to);
  resting_ = false;
  halted_ = false;
  if (to == q_) {
    // Same triangle: the same label, the same plan step; its controller works from anywhere
    // in the triangle (only its time bound and U-turn phase restart).
    if (event_driven_) start_step();
    return;
  }
  q_ = to;
  samples_.count_teleport();
  if (event_driven_) {
    samples_.seen_now();
    samples_.forget_crossings();
    see_transition("teleport");
  } else {
    samples_.count_unseen_teleport();
  }
}

}  // namespace tlmp::hybrid::detail
