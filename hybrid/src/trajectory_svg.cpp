// The trajectory as SVG overlays for abstraction::draw_svg, like the paper's Fig. 1
// (supervisor.hpp, trajectory_overlays).

#include <cstddef>
#include <vector>

#include "tlmp/hybrid/supervisor.hpp"

namespace tlmp::hybrid {

std::vector<abstraction::SvgPolyline> trajectory_overlays(const ExecutionResult& result) {
  const Trajectory& trajectory = result.trajectory;
  std::vector<abstraction::SvgPolyline> overlays;
  if (trajectory.samples.empty()) return overlays;
  abstraction::SvgPolyline path;
  path.colour = "#d62728";
  std::size_t next_teleport = 0;
  for (std::size_t i = 0; i < trajectory.samples.size(); ++i) {
    const Sample& s = trajectory.samples[i];
    // A teleport is two samples at its instant (from, to): the path breaks between them.
    if (next_teleport < trajectory.teleports.size() && i > 0 &&
        s.t == trajectory.teleports[next_teleport].t && s.x == trajectory.teleports[next_teleport].to) {
      overlays.push_back(path);
      path.points.clear();
      ++next_teleport;
    }
    path.points.push_back(s.x);
  }
  overlays.push_back(path);

  abstraction::SvgPolyline jumps;
  jumps.colour = "#7f7f7f";
  jumps.width_px = 1;
  jumps.dashed = true;
  for (const Teleport& jump : trajectory.teleports) {
    abstraction::SvgPolyline line = jumps;
    line.points = {jump.from, jump.to};
    line.markers = {jump.to};
    overlays.push_back(line);
  }

  // Circles at the divergences, like Fig. 1: where the supervisor replanned (the position at
  // that instant — after a teleport, its target) and where it found the violation.
  abstraction::SvgPolyline divergences;
  divergences.colour = "#1f77b4";
  divergences.width_px = 2;
  // Replans are in time order: one pass over the samples.
  std::size_t sample = 0;
  for (const Replan& r : trajectory.replans) {
    while (sample + 1 < trajectory.samples.size() && trajectory.samples[sample + 1].t <= r.t) ++sample;
    divergences.markers.push_back(trajectory.samples[sample].x);
  }
  if (result.violated && !trajectory.samples.empty()) divergences.markers.push_back(trajectory.samples.back().x);
  if (!divergences.markers.empty()) overlays.push_back(divergences);
  return overlays;
}

}  // namespace tlmp::hybrid
