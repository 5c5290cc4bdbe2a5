// Trajectories as the continuous semantics reads them (trajectory.hpp): the path of a
// simulated trajectory, and trajectory files through their reader in hybrid/trajectory_file.hpp.

#include "tlmp/verify/trajectory.hpp"

namespace tlmp::verify {

TimedPath parse_trajectory(std::string_view json_text, std::string_view source) {
  return timed_path(hybrid::read_trajectory_json(json_text, source));
}

TimedPath load_trajectory(const std::filesystem::path& file) {
  return timed_path(hybrid::load_trajectory_file(file));
}

TimedPath timed_path(const hybrid::Trajectory& trajectory) {
  TimedPath path;
  path.points.reserve(trajectory.samples.size());
  for (const hybrid::Sample& s : trajectory.samples) path.points.push_back(TimedPoint{s.t, s.x});
  path.cycle_from = trajectory.cycle_from;
  return path;
}

}  // namespace tlmp::verify
