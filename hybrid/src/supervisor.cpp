// The open-loop hybrid controller (Algorithms 1–2) and the closed-loop supervisor (Algorithm 3
// with Remark 1) under the adversary of Definition 1 (docs/hybrid.md, "Open loop, supervisor
// and adversary").
//
// Both are one event loop over the Simulator: the current plan step's controller runs until
// the next event — a crossing found by root finding (event-driven supervision), the next
// sample instant (sampled supervision), a teleport, the end of a controller phase, or the
// controller's time bound. The supervisor tracks the set of Büchi states consistent with the
// labels it has seen (the D' convention: a transition reads the label of the triangle
// entered), and at every transition it sees either advances along the plan, or counts a
// divergence, checks Remark 1's violation condition through the planner, and replans from
// (T(x), s) for the cheapest tracked state s. The open loop is the same loop without the
// supervisor: a divergence ends it.

#include "tlmp/hybrid/supervisor.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "adversary.hpp"

namespace tlmp::hybrid {

namespace {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace pl = tlmp::planning;
using Clock = std::chrono::steady_clock;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// An exit controller leaves within h0/δ; the run gives up on it (the robot "did not advance")
/// after this multiple of the bound, plus kBoundSlack seconds.
constexpr double kExitBoundFactor = 4;
constexpr double kBoundSlack = 1;
/// ExecutionOptions::slow_down halves the speed at most six times.
constexpr double kMinSpeedFactor = 1.0 / 64;

/// A start closer than this (barycentric units) to the exit edge is a U-turn of the plan: the
/// robot entered by the edge it must leave by.
constexpr double kOnExitEdge = 1e-6;

/// Random targets drawn per teleport before the adversary gives up on it.
constexpr std::size_t kTargetAttempts = 64;

/// Hang guard on the event loop (every iteration consumes an event or simulates).
constexpr std::size_t kMaxIterations = 10'000'000;

/// Two instants closer than this (relative) are the same event time.
constexpr double kSameTime = 1e-12;

bool reached(double t, double event) {
  return t >= event - kSameTime * std::max(1.0, std::abs(event));
}

std::string describe(const Point& x) {
  std::ostringstream out;
  out << '(' << x.x() << ", " << x.y() << ')';
  return out.str();
}

std::string describe_time(double t) {
  std::ostringstream out;
  out << t;
  return out.str();
}

/// The barycentric coordinate of x opposite vertex i of q (0 on edge i, 1 at vertex i).
double barycentric(const ab::Triangulation& t, TriangleId q, int i, const Point& x) {
  const ab::Triangle& triangle = t.triangle(q);
  const Point& a = t.vertices()[triangle.vertex[(i + 1) % 3]];
  const Point& b = t.vertices()[triangle.vertex[(i + 2) % 3]];
  const Point& c = t.vertices()[triangle.vertex[i]];
  const auto cross = [](const Point& u, const Point& v) { return u.x() * v.y() - u.y() * v.x(); };
  return cross(b - a, x - a) / cross(b - a, c - a);
}

/// x itself when it lies in the closed triangle q, else the nearest point of q along the
/// barycentric coordinates (negative ones set to 0): wall points found by root finding may lie
/// a rounding error outside, which the simulator would refuse as a start.
Point clamp_into(const ab::Triangulation& t, TriangleId q, const Point& x) {
  std::array<double, 3> lambda{};
  bool inside = true;
  for (int i = 0; i < 3; ++i) {
    lambda[i] = barycentric(t, q, i, x);
    if (lambda[i] < 0) {
      inside = false;
      lambda[i] = 0;
    }
  }
  if (inside) return x;
  const double sum = lambda[0] + lambda[1] + lambda[2];
  if (!(sum > 0)) return t.triangle(q).centroid;
  const ab::Triangle& triangle = t.triangle(q);
  Point y = Point::Zero();
  for (int i = 0; i < 3; ++i) y += (lambda[i] / sum) * t.vertices()[triangle.vertex[i]];
  return y;
}

/// The observation h(q) of every triangle as a letter of B (its valuation) and as names (the
/// letter of the observed word), one computation per label set.
class Observations {
 public:
  Observations(const ab::Triangulation& t, const au::Buchi& b) : t_(&t) {
    for (const auto& set : t.label_sets()) {
      logic::Letter letter;
      for (std::uint32_t region : set) letter.insert(t.region_names().at(region));
      valuation_.push_back(au::valuation_of(b, letter));
      letter_.push_back(std::move(letter));
    }
  }
  au::Valuation valuation(TriangleId q) const { return valuation_.at(t_->triangle(q).label); }
  const logic::Letter& letter(TriangleId q) const { return letter_.at(t_->triangle(q).label); }

 private:
  const ab::Triangulation* t_;
  std::vector<au::Valuation> valuation_;
  std::vector<logic::Letter> letter_;
};

/// Remark 1's bookkeeping: the states B can be in after reading the labels seen so far.
class BuchiTracker {
 public:
  /// B's initial states stepped on the first label (D' reads h(T(x0)) on Start → T(x0)).
  BuchiTracker(const au::Buchi& b, au::Valuation first) : b_(&b), states_(b.initial_states()) {
    std::sort(states_.begin(), states_.end());
    states_.erase(std::unique(states_.begin(), states_.end()), states_.end());
    read(first);
  }
  void read(au::Valuation letter) {
    std::vector<bool> next(b_->num_states(), false);
    for (au::StateId s : states_) {
      for (const au::Edge& e : b_->out(s)) {
        if (e.guard.matches(letter)) next[e.to.index()] = true;
      }
    }
    states_.clear();
    for (std::size_t s = 0; s < next.size(); ++s) {
      if (next[s]) states_.push_back(au::StateId(static_cast<std::uint32_t>(s)));
    }
  }
  const std::vector<au::StateId>& states() const { return states_; }

 private:
  const au::Buchi* b_;
  std::vector<au::StateId> states_;
};

/// A position on a plan's run prefix…, cycle, cycle, … (a halting plan ends at its goal, the
/// last prefix step).
class PlanCursor {
 public:
  explicit PlanCursor(pl::Plan plan) : plan_(std::move(plan)) {
    if (plan_.halts && plan_.prefix.empty()) plan_.prefix = plan_.cycle;
    if (plan_.prefix.empty() && plan_.cycle.empty()) throw std::logic_error("PlanCursor: an empty plan");
  }
  const pl::Plan& plan() const { return plan_; }
  const pl::PlanStep& step() const { return at(index_); }
  /// The halting plan's goal: the terminal controller's step.
  bool at_goal() const { return plan_.halts && index_ + 1 >= plan_.prefix.size(); }
  std::optional<pl::PlanStep> next() const {
    if (at_goal()) return std::nullopt;
    return at(index_ + 1);
  }
  /// Moves on; true when the move re-enters cycle[0] after a whole cycle (a lap).
  bool advance() {
    ++index_;
    const std::size_t p = plan_.prefix.size();
    return !plan_.halts && index_ > p && (index_ - p) % plan_.cycle.size() == 0;
  }
  /// The current step is cycle[0] of a non-halting plan (a lap begins here).
  bool at_cycle_start() const {
    const std::size_t p = plan_.prefix.size();
    return !plan_.halts && index_ >= p && (index_ - p) % plan_.cycle.size() == 0;
  }
  /// The steps after the current one, for one cycle's length (the observed word's cycle).
  std::vector<pl::PlanStep> one_cycle_ahead() const {
    std::vector<pl::PlanStep> steps;
    for (std::size_t k = 1; k <= plan_.cycle.size(); ++k) steps.push_back(at(index_ + k));
    return steps;
  }

 private:
  const pl::PlanStep& at(std::size_t i) const {
    const std::size_t p = plan_.prefix.size();
    if (i < p) return plan_.prefix[i];
    if (plan_.halts) return plan_.prefix.back();
    return plan_.cycle[(i - p) % plan_.cycle.size()];
  }
  pl::Plan plan_;
  std::size_t index_ = 0;
};

/// The first triangle of a plan (the one it starts in).
std::optional<TriangleId> first_triangle(const pl::Plan& plan) {
  if (!plan.prefix.empty()) return plan.prefix.front().triangle;
  if (!plan.cycle.empty()) return plan.cycle.front().triangle;
  return std::nullopt;
}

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

void validate(const ExecutionOptions& options) {
  if (options.mode == SupervisionMode::Sampled &&
      (!(options.sample_dt > 0) || !std::isfinite(options.sample_dt))) {
    throw std::invalid_argument("ExecutionOptions: sample_dt must be a finite number > 0, got " +
                                describe_time(options.sample_dt));
  }
  if (options.slow_down && options.mode != SupervisionMode::Sampled) {
    throw std::invalid_argument("ExecutionOptions: slow_down applies to sampled supervision only");
  }
  if (options.laps == 0) throw std::invalid_argument("ExecutionOptions: laps must be >= 1");
  if (!(options.max_time > 0) || std::isnan(options.max_time)) {
    throw std::invalid_argument("ExecutionOptions: max_time must be > 0, got " +
                                describe_time(options.max_time));
  }
}

void validate(const AdversaryOptions& adversary) {
  if (!(adversary.horizon >= 0) || !std::isfinite(adversary.horizon)) {
    throw std::invalid_argument("AdversaryOptions: horizon must be a finite number >= 0, got " +
                                describe_time(adversary.horizon));
  }
}

class Execution {
 public:
  Execution(const ab::Triangulation& t, const au::Buchi& b, const pl::Planner& planner,
            const Point& x0, const ExecutionOptions& options, bool supervised)
      : tri_(t),
        planner_(planner),
        options_(options),
        supervised_(supervised),
        event_driven_(!supervised || options.mode == SupervisionMode::EventDriven),
        observations_(t, b),
        simulator_(t, options.simulator),
        x_(x0) {
    const auto location = t.locate(x0);
    if (!location.triangle) {
      throw std::invalid_argument("the start point " + describe(x0) + " is not in the free space");
    }
    q_ = *location.triangle;
    seen_ = q_;
    tracker_.emplace(b, observations_.valuation(q_));
  }

  /// The adversary's jumps (closed loop only); validates the script.
  void set_adversary(const AdversaryOptions& adversary) {
    validate(adversary);
    adversary_ = adversary;
    rng_.seed(adversary.seed);
    space_.emplace(tri_, q_);
    double horizon = adversary.horizon;
    if (horizon == 0 && adversary.script.empty() && adversary.teleports > 0 &&
        planner_.plan().satisfiable) {
      horizon = planned_duration();
    }
    schedule_ = detail::teleport_schedule(tri_, *space_, adversary, horizon, rng_);
  }

  ExecutionResult run() {
    const auto start = Clock::now();
    result_.trajectory.samples.push_back({t_, x_});
    entered_.push_back(q_);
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
      note_cycle_entry();
      start_step();
      loop();
    }
    finish();
    result_.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return std::move(result_);
  }

 private:
  // ---- the event loop ----

  void loop() {
    for (std::size_t iteration = 0; !done_; ++iteration) {
      if (iteration >= kMaxIterations) {
        stop("iteration limit reached (" + std::to_string(kMaxIterations) + " events)");
        return;
      }
      if (goal_reached() && !teleport_pending()) {
        result_.accepted = true;
        stop(cursor_->plan().halts ? "halted in the goal triangle"
                                   : std::to_string(result_.laps_completed) + " laps completed");
        return;
      }
      if (reached(t_, options_.max_time)) {
        stop("max_time reached (" + describe_time(options_.max_time) + " s)");
        return;
      }
      const double t_teleport = teleport_pending() ? schedule_[next_teleport_].t : kInfinity;
      const double t_sample = event_driven_ ? kInfinity : next_sample_time();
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

  /// One simulator run of the active controller up to t_end (or the first crossing, in the
  /// event-driven mode). Under sampled supervision the controller's field goes on acting after
  /// the robot has left the controller's triangle (the supervisor has not noticed yet), but as
  /// the input u(t) ∈ U of (1): saturated at u_max, held for output_dt at a time (outside its
  /// triangle the affine field is no longer bounded by its vertex velocities).
  void simulate_until(double t_end) {
    x_ = clamp_into(tri_, q_, x_);
    AffineField field = active_.field;
    bool stop_at_crossing = true;
    if (!event_driven_ && q_ != active_.triangle) {
      field = saturated_hold(active_.field, x_);
      t_end = std::min(t_end, t_ + options_.simulator.output_dt);
      stop_at_crossing = false;
    }
    const RunResult r = simulator_.run(field, t_, x_, q_, t_end, stop_at_crossing,
                                       &result_.trajectory.samples);
    for (const Crossing& c : r.crossings) {
      if (!c.to) continue;  // a wall: the robot stops there (HitWall below)
      ++result_.crossings;
      result_.trajectory.transitions.push_back({c.t, c.from, *c.to, false});
      entered_.push_back(*c.to);
      ++unseen_transitions_;
      ++crossings_since_sample_;
    }
    t_ = r.t;
    q_ = r.triangle;
    x_ = r.reason == StopReason::HitWall ? clamp_into(tri_, q_, r.x) : r.x;
    switch (r.reason) {
      case StopReason::Crossed:
        // Sampled: the robot left the controller's triangle unseen; it goes on next time.
        if (event_driven_) {
          unseen_transitions_ = 0;
          see_transition(crossings_since_sample_ > 1 ? "missed transition" : "unexpected triangle");
          crossings_since_sample_ = 0;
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

  /// The constant field u(x) saturated at u_max.
  AffineField saturated_hold(const AffineField& field, const Point& x) const {
    AffineField hold;
    const Point u = field(x);
    const double speed = u.norm();
    const double u_max = options_.controllers.u_max;
    hold.g = speed > u_max ? Point(u * (u_max / speed)) : u;
    return hold;
  }

  /// The robot stopped moving: halted by the terminal controller, or at a wall or an
  /// equilibrium of a field acting outside its triangle (sampled supervision).
  void come_to_rest(bool halted) {
    resting_ = true;
    halted_ = halted;
    if (!halted && event_driven_) robot_stopped();
  }

  void rest_until(double t_next) {
    if (t_next > t_) {
      t_ = t_next;
      result_.trajectory.samples.push_back({t_, x_});
    }
  }

  /// Everything due at t_: the end of a U-turn phase, a teleport, a sample instant, the
  /// controller's time bound.
  void handle_instant() {
    if (active_.switch_at && reached(t_, *active_.switch_at)) {
      active_.field = active_.after;
      active_.switch_at.reset();
      active_.bound_end = t_ + active_.after_bound;
    }
    while (!done_ && teleport_pending() && reached(t_, schedule_[next_teleport_].t)) teleport();
    if (done_) return;
    if (!event_driven_ && reached(t_, next_sample_time())) {
      ++sample_index_;
      supervise_sample();
      if (done_) return;
    }
    if (event_driven_ && !resting_ && reached(t_, active_.bound_end)) {
      if (active_.terminal) {
        // u = k (c − x) keeps the robot in the goal triangle: it has halted there, up to
        // numerics, even if the speed is not yet below halt_speed.
        result_.notes.push_back("the terminal controller had not slowed below halt_speed by t = " +
                                describe_time(t_) + "; the robot is taken as halted");
        come_to_rest(true);
      } else {
        robot_stopped();
      }
    }
  }

  // ---- the supervisor (Algorithm 3) ----

  /// Sampled supervision: the position is seen now, and only now.
  void supervise_sample() {
    const bool moved = q_ != seen_;
    const std::size_t transitions = unseen_transitions_;
    result_.missed_transitions += transitions - (moved && transitions > 0 ? 1 : 0);
    unseen_transitions_ = 0;
    const char* reason = teleported_since_sample_ ? "teleport"
                         : crossings_since_sample_ > 1 ? "missed transition"
                                                       : "unexpected triangle";
    teleported_since_sample_ = false;
    crossings_since_sample_ = 0;
    if (moved) {
      see_transition(reason);
    } else if (resting_ && !halted_) {
      robot_stopped();
    }
  }

  /// The supervisor sees the robot in q_ ≠ seen_ (a crossing, a teleport, or a sample).
  void see_transition(const std::string& reason) {
    seen_ = q_;
    tracker_->read(observations_.valuation(q_));
    const auto next = cursor_->next();
    if (next && next->triangle == q_) {
      at_lap_boundary_ = cursor_->advance();
      if (at_lap_boundary_) ++result_.laps_completed;
      note_cycle_entry();
      start_step();
      return;
    }
    diverge(reason);
  }

  /// The robot did not leave its triangle as planned (a wall, a stop, the time bound).
  void robot_stopped() { diverge("robot stopped"); }

  /// Algorithm 3 lines 10–16: T(x) is not the expected triangle.
  void diverge(const std::string& reason) {
    ++result_.divergences;
    if (!supervised_) {
      stop("left the plan in triangle " + std::to_string(q_.value()) + " (" + reason +
           "): the open loop does not replan");
      return;
    }
    replan(reason);
  }

  /// The cost-to-go of (q, s) on the planner's policy, if (q, s) is one of its product states
  /// (in the length model, the cheapest entry into q).
  std::optional<double> policy_cost(TriangleId q, au::StateId s) const {
    const au::Product& a = planner_.product();
    const au::Policy& policy = planner_.policy();
    std::vector<std::uint32_t> system_states;
    // The planner's system: |Q| states (hops), or 4|Q| (length: 3q + k entered by edge k,
    // 3|Q| + q at the start point).
    const std::size_t n = tri_.num_triangles();
    if (planner_.system().letter.size() == n) {
      system_states.push_back(q.value());
    } else {
      for (std::uint32_t k = 0; k < 3; ++k) system_states.push_back(3 * q.value() + k);
      system_states.push_back(static_cast<std::uint32_t>(3 * n) + q.value());
    }
    std::optional<double> best;
    for (std::uint32_t state : system_states) {
      if (state >= a.system_states) continue;
      const auto p = a.find(state, s);
      if (!p || !policy.can_accept(*p)) continue;
      if (!best || policy.cost[p->index()] < *best) best = policy.cost[p->index()];
    }
    return best;
  }

  /// A point of the free space that locates in q: x_ itself, or x_ moved a little towards q's
  /// centroid when x_ is on an edge that locates in the neighbour.
  Point point_in(TriangleId q) const {
    if (tri_.locate(x_).triangle == q) return x_;
    const Point& c = tri_.triangle(q).centroid;
    for (double step : {1e-9, 1e-6, 1e-3}) {
      const Point y = x_ + step * (c - x_);
      if (tri_.locate(y).triangle == q) return y;
    }
    return c;
  }

  /// Remark 1 and Algorithm 3 line 15: a violation when no tracked state can accept from
  /// T(x); otherwise the plan from (T(x), s) for the cheapest tracked state s.
  void replan(const std::string& reason) {
    const Point x = point_in(q_);
    std::optional<au::StateId> best;
    double best_cost = kInfinity;
    std::optional<pl::Plan> best_plan;
    for (au::StateId s : tracker_->states()) {
      if (!planner_.can_accept(q_, s)) continue;
      std::optional<pl::Plan> fresh;
      std::optional<double> cost = policy_cost(q_, s);
      if (!cost) {
        // (T(x), s) was not reached from x0: only a plan of its own tells its cost.
        fresh = planner_.replan(x, s);
        if (!fresh->satisfiable) continue;
        cost = fresh->cost;
      }
      if (!best || *cost < best_cost) {
        best = s;
        best_cost = *cost;
        best_plan = std::move(fresh);
      }
    }
    if (!best) {
      result_.violated = true;
      stop("violated: no accepting continuation from triangle " + std::to_string(q_.value()) +
           " after the labels observed (Remark 1)");
      return;
    }
    if (result_.trajectory.replans.size() >= options_.max_replans) {
      stop("max_replans reached (" + std::to_string(options_.max_replans) + ")");
      return;
    }
    pl::Plan plan = best_plan ? std::move(*best_plan) : planner_.replan(x, *best);
    if (!plan.satisfiable || first_triangle(plan) != q_) {
      throw std::logic_error("replan from triangle " + std::to_string(q_.value()) +
                             " and Büchi state " + std::to_string(best->value()) +
                             " did not give a plan starting there");
    }
    result_.trajectory.replans.push_back({t_, q_, *best, reason});
    if (options_.slow_down) adapt_speed(*best);
    cursor_.emplace(std::move(plan));
    at_lap_boundary_ = false;
    lap_start_.reset();
    previous_lap_start_.reset();
    note_cycle_entry();
    start_step();
  }

  // ---- controllers ----

  const ExitController& exit_controller(TriangleId q, int edge) {
    const std::size_t key = 3 * q.index() + static_cast<std::size_t>(edge);
    auto it = exit_controllers_.find(key);
    if (it == exit_controllers_.end()) {
      it = exit_controllers_.emplace(key, make_exit_controller(tri_, q, edge, options_.controllers)).first;
    }
    return it->second;
  }

  const TerminalController& terminal_controller(TriangleId q) {
    auto it = terminal_controllers_.find(q.index());
    if (it == terminal_controllers_.end()) {
      it = terminal_controllers_.emplace(q.index(), make_terminal_controller(tri_, q, options_.controllers)).first;
    }
    return it->second;
  }

  /// The edge of step q towards the plan's next triangle (they are neighbours on a plan).
  int exit_edge(TriangleId q, TriangleId next) const {
    const auto edge = shared_edge(tri_, q, next);
    if (!edge) {
      throw std::logic_error("plan step from triangle " + std::to_string(q.value()) + " to " +
                             std::to_string(next.value()) + ": the triangles are not neighbours");
    }
    return *edge;
  }

  /// Time for the terminal controller u = k (c − x) to slow the robot below halt_speed from x
  /// (|u| decays as e^{−kt}), doubled, plus slack.
  double terminal_time(const TerminalController& c, const Point& x) const {
    const double speed = c.field(x).norm();
    const double halt = std::max(options_.simulator.halt_speed, 1e-300);
    const double decades = std::log(std::max(speed / halt, std::exp(1.0)));
    return 2 * decades / c.gain + kBoundSlack;
  }

  /// ExecutionOptions::slow_down: half speed after a replan from the Büchi state of the replan
  /// before it, full speed after one from another state.
  void adapt_speed(au::StateId s) {
    speed_ = last_replan_state_ == s ? std::max(speed_ / 2, kMinSpeedFactor) : 1.0;
    last_replan_state_ = s;
    result_.min_speed_factor = std::min(result_.min_speed_factor, speed_);
  }

  /// The step's controller, its field scaled by speed_ (slow_down): the same flow lines,
  /// traversed 1 / speed_ times slower, so every time allowance is divided by speed_.
  void start_step() {
    start_step_at_full_speed();
    if (speed_ == 1) return;
    active_.field.F *= speed_;
    active_.field.g *= speed_;
    active_.after.F *= speed_;
    active_.after.g *= speed_;
    active_.after_bound /= speed_;
    if (active_.switch_at) active_.switch_at = t_ + (*active_.switch_at - t_) / speed_;
    if (active_.bound_end != kInfinity) active_.bound_end = t_ + (active_.bound_end - t_) / speed_;
  }

  /// The controller of the current plan step, from the robot's position now.
  void start_step_at_full_speed() {
    resting_ = false;
    halted_ = false;
    const TriangleId q = cursor_->step().triangle;
    active_ = ActiveController{};
    active_.triangle = q;
    if (cursor_->at_goal()) {
      const TerminalController& c = terminal_controller(q);
      active_.field = c.field;
      active_.terminal = true;
      active_.bound_end = t_ + terminal_time(c, x_);
      return;
    }
    const int edge = exit_edge(q, cursor_->next()->triangle);
    const ExitController& exit = exit_controller(q, edge);
    const double bound = kExitBoundFactor * exit.exit_time_bound() + kBoundSlack;
    if (barycentric(tri_, q, edge, x_) < kOnExitEdge) {
      // λ_e(x(t)) = 1/3 − (1/3 − λ_e(x0)) e^{−kt} under u = k (c − x): 1/6 after ln 2 / k.
      const TerminalController& entry = terminal_controller(q);
      active_.field = entry.field;
      active_.switch_at = t_ + std::log(2.0) / entry.gain;
      active_.after = exit.field;
      active_.after_bound = bound;
      active_.bound_end = kInfinity;
      return;
    }
    active_.field = exit.field;
    active_.bound_end = t_ + bound;
  }

  /// The open-loop plan's duration estimate: the exit-time bounds of its steps (laps rounds
  /// of a cycle); the adversary's default horizon.
  double planned_duration() {
    PlanCursor cursor(planner_.plan());
    double total = 0;
    std::size_t steps = cursor.plan().prefix.size();
    if (!cursor.plan().halts) steps += options_.laps * cursor.plan().cycle.size();
    for (std::size_t k = 0; k < steps && !cursor.at_goal(); ++k) {
      const TriangleId q = cursor.step().triangle;
      total += exit_controller(q, exit_edge(q, cursor.next()->triangle)).exit_time_bound();
      cursor.advance();
    }
    return std::max(total, 1.0);
  }

  // ---- the adversary (Definition 1) ----

  bool teleport_pending() const {
    return next_teleport_ < schedule_.size() && schedule_[next_teleport_].t <= options_.max_time;
  }

  double next_sample_time() const {
    return static_cast<double>(sample_index_ + 1) * options_.sample_dt;
  }

  /// Whether jumping into q keeps φ satisfiable for the tracked states (Definition 1 (iii)).
  bool harmless_target(TriangleId q) const {
    BuchiTracker trial = *tracker_;
    if (q != q_) trial.read(observations_.valuation(q));
    for (au::StateId s : trial.states()) {
      if (planner_.can_accept(q, s)) return true;
    }
    return false;
  }

  std::optional<Point> random_target() {
    for (std::size_t attempt = 0; attempt < kTargetAttempts; ++attempt) {
      const Point y = space_->sample(rng_).first;
      const auto location = tri_.locate(y);
      if (location.triangle && harmless_target(*location.triangle)) return y;
    }
    return std::nullopt;
  }

  void teleport() {
    const detail::ScheduledTeleport jump = schedule_[next_teleport_++];
    const std::optional<Point> target = jump.to ? jump.to : random_target();
    if (!target) {
      result_.notes.push_back("teleport at t = " + describe_time(t_) + " skipped: no target keeping " +
                              "the specification satisfiable in " + std::to_string(kTargetAttempts) +
                              " random draws");
      return;
    }
    const Point from = x_;
    x_ = *target;
    const TriangleId to = *tri_.locate(x_).triangle;
    result_.trajectory.teleports.push_back({t_, from, x_});
    result_.trajectory.samples.push_back({t_, x_});
    resting_ = false;
    halted_ = false;
    if (to == q_) {
      // Same triangle: the same label, the same plan step; its controller works from anywhere
      // in the triangle (only its time bound and U-turn phase restart).
      if (event_driven_) start_step();
      return;
    }
    result_.trajectory.transitions.push_back({t_, q_, to, true});
    entered_.push_back(to);
    q_ = to;
    ++unseen_transitions_;
    if (event_driven_) {
      unseen_transitions_ = 0;
      crossings_since_sample_ = 0;
      see_transition("teleport");
    } else {
      teleported_since_sample_ = true;
    }
  }

  /// Remembers when the robot entered cycle[0] of the current plan, so that a run ended after
  /// its laps knows when its last lap began (Trajectory::cycle_from).
  void note_cycle_entry() {
    if (!cursor_->at_cycle_start()) return;
    previous_lap_start_ = lap_start_;
    lap_start_ = t_;
  }

  // ---- the end ----

  bool goal_reached() const {
    if (!cursor_) return false;
    if (cursor_->plan().halts) return halted_ && cursor_->at_goal() && q_ == cursor_->step().triangle;
    return at_lap_boundary_ && result_.laps_completed >= options_.laps;
  }

  void stop(std::string reason) {
    done_ = true;
    result_.stop_reason = std::move(reason);
  }

  void finish() {
    std::vector<logic::Letter> letters;
    for (TriangleId q : entered_) letters.push_back(observations_.letter(q));
    logic::LassoWord& word = result_.observed_word;
    if (result_.accepted && cursor_ && !cursor_->plan().halts) {
      result_.trajectory.cycle_from = previous_lap_start_;
      word.prefix = std::move(letters);
      for (const pl::PlanStep& step : cursor_->one_cycle_ahead()) {
        word.cycle.push_back(observations_.letter(step.triangle));
      }
    } else {
      // The robot stays where it ended: the last label forever.
      word.cycle.push_back(letters.back());
      letters.pop_back();
      word.prefix = std::move(letters);
    }
    result_.final_buchi = tracker_->states();
    result_.simulator_stats = simulator_.stats();
  }

  const ab::Triangulation& tri_;
  const pl::Planner& planner_;
  ExecutionOptions options_;
  bool supervised_;
  bool event_driven_;
  Observations observations_;
  Simulator simulator_;

  ExecutionResult result_;
  double t_ = 0;
  Point x_;
  TriangleId q_;       // T(x), the triangle the robot is in
  TriangleId seen_;    // the triangle the supervisor last saw it in
  std::vector<TriangleId> entered_;  // every triangle entered, the start first
  std::optional<BuchiTracker> tracker_;
  std::optional<PlanCursor> cursor_;
  ActiveController active_;
  std::map<std::size_t, ExitController> exit_controllers_;
  std::map<std::size_t, TerminalController> terminal_controllers_;
  bool resting_ = false;
  double speed_ = 1;  ///< the factor on the steps' fields (slow_down)
  std::optional<au::StateId> last_replan_state_;
  bool halted_ = false;
  bool at_lap_boundary_ = false;
  std::optional<double> lap_start_;           // the last entry into cycle[0]
  std::optional<double> previous_lap_start_;  // the one before: where the last lap began
  bool done_ = false;

  // Sampled supervision.
  std::size_t sample_index_ = 0;
  std::size_t unseen_transitions_ = 0;
  std::size_t crossings_since_sample_ = 0;
  bool teleported_since_sample_ = false;

  // The adversary.
  AdversaryOptions adversary_;
  std::mt19937_64 rng_;
  std::optional<detail::FreeSpaceSampler> space_;
  std::vector<detail::ScheduledTeleport> schedule_;
  std::size_t next_teleport_ = 0;
};

}  // namespace

ExecutionResult run_open_loop(const ab::Triangulation& t, const au::Buchi& b,
                              const pl::Planner& planner, const Point& x0,
                              const ExecutionOptions& options) {
  ExecutionOptions open = options;
  open.mode = SupervisionMode::EventDriven;
  validate(open);
  return Execution(t, b, planner, x0, open, false).run();
}

ExecutionResult run_closed_loop(const ab::Triangulation& t, const au::Buchi& b,
                                const pl::Planner& planner, const Point& x0,
                                const ExecutionOptions& options, const AdversaryOptions& adversary) {
  validate(options);
  Execution execution(t, b, planner, x0, options, true);
  execution.set_adversary(adversary);
  return execution.run();
}

}  // namespace tlmp::hybrid
