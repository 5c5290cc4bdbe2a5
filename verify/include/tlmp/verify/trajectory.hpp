#pragma once
/// \file
/// A trajectory as the continuous semantics reads it (paper Sec. IV-B): a time-stamped polyline
/// x(t), linear between consecutive points, with jumps (the adversary's teleports,
/// Definition 1) as consecutive points with the same time. x is right-continuous: at a jump
/// instant the robot is at the last point of that time, the earlier ones being left limits.
/// After the last point the robot stays there forever (the final state held).
///
/// Read from TRAJ.json of `tlmp simulate --out` or from a hand-written file with just
/// `{"samples": [[t, x, y], …]}` (docs/verify.md); the file format itself, writer and reader,
/// is hybrid/trajectory_file.hpp.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/hybrid/supervisor.hpp"
#include "tlmp/hybrid/trajectory_file.hpp"

namespace tlmp::verify {

struct TimedPoint {
  double t = 0;
  abstraction::Point x = abstraction::Point::Zero();
};

/// Points in non-decreasing time order, at least one, all finite.
struct TimedPath {
  std::vector<TimedPoint> points;
  /// A periodic run (hybrid::Trajectory::cycle_from, TRAJ.json `cycle_from`): from this time,
  /// which must lie in [first time, last time), the path up to the last point repeats forever —
  /// at the last point's time the robot jumps back to x(cycle_from) and goes round again.
  /// Nothing: the final state is held forever.
  std::optional<double> cycle_from;
};

/// Bad trajectory file: `SOURCE: FIELD: what is wrong` (e.g.
/// `run.json: samples[3]: time 1.5 is before the previous sample's 2`), or SOURCE:LINE:COLUMN
/// for JSON syntax errors — hybrid::TrajectoryFileError, the reader's error. The CLI prints it
/// after `tlmp: error: ` with exit status 2.
using TrajectoryError = hybrid::TrajectoryFileError;

/// Parses a trajectory given as JSON text: hybrid::read_trajectory_json as a TimedPath (an
/// object with `samples`, an array of [t, x, y] triples of finite numbers, non-empty, times
/// non-decreasing, and optionally `cycle_from`, a number in [first time, last time); other
/// members are ignored).
TimedPath parse_trajectory(std::string_view json_text, std::string_view source);
/// Reads a trajectory file (hybrid::load_trajectory_file); a missing or unreadable file is a
/// TrajectoryError naming it.
TimedPath load_trajectory(const std::filesystem::path& file);

/// The path of a simulated trajectory (its samples: every output step, every crossing, both
/// ends of every teleport at its instant) and its cycle_from.
TimedPath timed_path(const hybrid::Trajectory& trajectory);

}  // namespace tlmp::verify
