#pragma once
// The adversary of Definition 1, the part that does not depend on the supervisor's state:
// where it may put the robot (the free space of x0's connected component, uniformly by area)
// and when (K random instants, or a validated script). Which of the drawn targets it may use
// (those that do not falsify φ) is decided by the supervisor, which knows the tracked Büchi
// states (Execution::harmless_target).

#include <cstddef>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/hybrid/supervisor.hpp"

namespace tlmp::hybrid::detail {

/// Uniform random points of the free space of one connected component of the triangulation
/// (Definition 1 (ii): the robot stays in the connected workspace), by area.
class FreeSpaceSampler {
 public:
  /// The component of `start` (triangles connected through interior edges).
  FreeSpaceSampler(const abstraction::Triangulation& t, TriangleId start);

  bool contains(TriangleId q) const { return in_component_.at(q.index()); }
  /// A point drawn uniformly by area, with the triangle it was drawn in.
  std::pair<Point, TriangleId> sample(std::mt19937_64& rng) const;

 private:
  const abstraction::Triangulation* t_;
  std::vector<bool> in_component_;
  std::vector<TriangleId> triangles_;    // of the component
  std::vector<double> cumulative_area_;  // parallel to triangles_
};

/// One jump of the adversary's schedule: its instant and, for a scripted one, its target (a
/// random one gets its target when it happens, from the supervisor's state then).
struct ScheduledTeleport {
  double t = 0;
  std::optional<Point> to;
};

/// The schedule in time order: the script when given (validated: finite times ≥ 0, targets in
/// the free space of the sampler's component — std::invalid_argument naming the entry
/// otherwise), else `adversary.teleports` instants uniform in [0, horizon].
std::vector<ScheduledTeleport> teleport_schedule(const abstraction::Triangulation& t,
                                                 const FreeSpaceSampler& space,
                                                 const AdversaryOptions& adversary, double horizon,
                                                 std::mt19937_64& rng);

/// The adversary during a run: its schedule, consumed in time order, and the random draws of
/// its targets (one generator, seeded once, for the instants and the targets).
class Adversary {
 public:
  /// No jumps (the open loop).
  Adversary() = default;
  /// Validates `options` (std::invalid_argument) and draws the schedule; `default_horizon` is
  /// asked for the horizon of random instants when options.horizon is 0 and jumps are random.
  Adversary(const abstraction::Triangulation& t, TriangleId start, const AdversaryOptions& options,
            const std::function<double()>& default_horizon);
  /// A jump is due at or before max_time.
  bool pending(double max_time) const {
    return next_ < schedule_.size() && schedule_[next_].t <= max_time;
  }
  /// The instant of the next jump (only when one is pending).
  double next_time() const { return schedule_[next_].t; }
  /// The next jump, consumed.
  ScheduledTeleport take() { return schedule_[next_++]; }
  /// A random point of the free space whose triangle `harmless` accepts, from at most
  /// kTargetAttempts draws.
  std::optional<Point> random_target(const std::function<bool(TriangleId)>& harmless);

  /// Random targets drawn per teleport before the adversary gives up on it.
  static constexpr std::size_t kTargetAttempts = 64;

 private:
  const abstraction::Triangulation* t_ = nullptr;
  std::mt19937_64 rng_;
  std::optional<FreeSpaceSampler> space_;
  std::vector<ScheduledTeleport> schedule_;
  std::size_t next_ = 0;
};

}  // namespace tlmp::hybrid::detail
