// The adversary's space, schedule and targets (Definition 1); see adversary.hpp.
#include "adversary.hpp"

#include "common.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tlmp::hybrid::detail {

namespace {

std::string script_entry(std::size_t i) { return "adversary script[" + std::to_string(i) + "]"; }

}  // namespace

FreeSpaceSampler::FreeSpaceSampler(const abstraction::Triangulation& t, TriangleId start)
    : t_(&t), in_component_(t.num_triangles(), false) {
  // Breadth-first search through interior edges: the triangles the robot can reach.
  std::vector<TriangleId> queue{start};
  in_component_.at(start.index()) = true;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const abstraction::Triangle& triangle = t.triangle(queue[head]);
    for (int k = 0; k < 3; ++k) {
      const auto& neighbour = triangle.neighbour[k];
      if (triangle.edge_kind[k] != abstraction::EdgeKind::Interior || !neighbour) continue;
      if (in_component_[neighbour->index()]) continue;
      in_component_[neighbour->index()] = true;
      queue.push_back(*neighbour);
    }
  }
  std::sort(queue.begin(), queue.end());
  double total = 0;
  for (TriangleId q : queue) {
    total += t.triangle(q).area;
    triangles_.push_back(q);
    cumulative_area_.push_back(total);
  }
}

std::pair<Point, TriangleId> FreeSpaceSampler::sample(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double a = unit(rng) * cumulative_area_.back();
  auto it = std::upper_bound(cumulative_area_.begin(), cumulative_area_.end(), a);
  if (it == cumulative_area_.end()) --it;
  const TriangleId q = triangles_[static_cast<std::size_t>(it - cumulative_area_.begin())];
  // Uniform in the triangle: the square-root rule for barycentric coordinates.
  const abstraction::Triangle& triangle = t_->triangle(q);
  const Point& v0 = t_->vertices()[triangle.vertex[0]];
  const Point& v1 = t_->vertices()[triangle.vertex[1]];
  const Point& v2 = t_->vertices()[triangle.vertex[2]];
  const double r1 = std::sqrt(unit(rng));
  const double r2 = unit(rng);
  const Point x = (1 - r1) * v0 + r1 * (1 - r2) * v1 + r1 * r2 * v2;
  return {x, q};
}

std::vector<ScheduledTeleport> teleport_schedule(const abstraction::Triangulation& t,
                                                 const FreeSpaceSampler& space,
                                                 const AdversaryOptions& adversary, double horizon,
                                                 std::mt19937_64& rng) {
  std::vector<ScheduledTeleport> schedule;
  if (!adversary.script.empty()) {
    for (std::size_t i = 0; i < adversary.script.size(); ++i) {
      const AdversaryOptions::Scripted& jump = adversary.script[i];
      if (!std::isfinite(jump.t) || jump.t < 0) {
        std::ostringstream out;
        out << script_entry(i) << ": the time " << jump.t << " is not a finite number >= 0";
        throw std::invalid_argument(out.str());
      }
      if (!std::isfinite(jump.to.x()) || !std::isfinite(jump.to.y())) {
        throw std::invalid_argument(script_entry(i) + ": the target " + describe(jump.to) +
                                    " is not a finite point");
      }
      const auto location = t.locate(jump.to);
      if (!location.triangle) {
        throw std::invalid_argument(script_entry(i) + ": the target " + describe(jump.to) +
                                    " is outside the free space");
      }
      if (!space.contains(*location.triangle)) {
        throw std::invalid_argument(script_entry(i) + ": the target " + describe(jump.to) +
                                    " is not in the start point's connected part of the free "
                                    "space (Definition 1 (ii))");
      }
      schedule.push_back({jump.t, jump.to});
    }
    std::stable_sort(schedule.begin(), schedule.end(),
                     [](const ScheduledTeleport& a, const ScheduledTeleport& b) { return a.t < b.t; });
    return schedule;
  }
  std::uniform_real_distribution<double> instant(0.0, horizon);
  for (std::size_t k = 0; k < adversary.teleports; ++k) schedule.push_back({instant(rng), std::nullopt});
  std::sort(schedule.begin(), schedule.end(),
            [](const ScheduledTeleport& a, const ScheduledTeleport& b) { return a.t < b.t; });
  return schedule;
}

Adversary::Adversary(const abstraction::Triangulation& t, TriangleId start,
                     const AdversaryOptions& options, const std::function<double()>& default_horizon)
    : t_(&t) {
  if (!(options.horizon >= 0) || !std::isfinite(options.horizon)) {
    throw std::invalid_argument("AdversaryOptions: horizon must be a finite number >= 0, got " +
                                describe_time(options.horizon));
  }
  rng_.seed(options.seed);
  space_.emplace(t, start);
  double horizon = options.horizon;
  if (horizon == 0 && options.script.empty() && options.teleports > 0) horizon = default_horizon();
  schedule_ = teleport_schedule(t, *space_, options, horizon, rng_);
}

std::optional<Point> Adversary::random_target(const std::function<bool(TriangleId)>& harmless) {
  for (std::size_t attempt = 0; attempt < kTargetAttempts; ++attempt) {
    const Point y = space_->sample(rng_).first;
    const auto location = t_->locate(y);
    if (location.triangle && harmless(*location.triangle)) return y;
  }
  return std::nullopt;
}

}  // namespace tlmp::hybrid::detail
