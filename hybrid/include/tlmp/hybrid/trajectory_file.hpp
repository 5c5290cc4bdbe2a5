#pragma once
/// \file
/// The trajectory file TRAJ.json (docs/hybrid.md, "Trajectory files"): the writer of
/// `tlmp simulate --out` and the reader of `tlmp verify`, side by side, so that the format has
/// one home. The file is one JSON object with samples [[t, x, y], …], transitions
/// [{t, from, to, teleport}], teleports [{t, from: [x, y], to: [x, y]}], replans
/// [{t, triangle, buchi, reason}], the plan {halts, prefix, cycle} (steps {triangle, buchi,
/// point}), the summary counts, `world` and `formula` as given, and cycle_from for an accepted
/// run of a non-halting plan. The path x(t) is defined by `samples` and `cycle_from` alone:
/// those are what the reader reads (a hand-written `{"samples": [[t, x, y], …]}` is a
/// trajectory file too); the other members are for people and plots.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "tlmp/hybrid/supervisor.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::hybrid {

/// The TRAJ.json text of a run: the whole format above, `world` and `formula` as given.
/// Numbers are written so that they read back to the same doubles (a non-finite one as null).
std::string trajectory_json(const ExecutionResult& result, const planning::Plan& plan,
                            std::string_view world, std::string_view formula);

/// Bad trajectory file: `SOURCE: FIELD: what is wrong` (e.g.
/// `run.json: samples[3]: time 1.5 is before the previous sample's 2`), or SOURCE:LINE:COLUMN
/// for JSON syntax errors; `SOURCE: field given twice` names a repeated member at any depth.
class TrajectoryFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads trajectory JSON text (`source` names it in errors): an object with `samples`, an
/// array of [t, x, y] triples of finite numbers, non-empty, times non-decreasing, and
/// optionally `cycle_from`, a number in [first time, last time). The result has the samples
/// and cycle_from; its transitions, teleports and replans are empty (other members are
/// ignored). Throws TrajectoryFileError.
Trajectory read_trajectory_json(std::string_view text, std::string_view source);

/// Reads a trajectory file as read_trajectory_json; a missing or unreadable file is a
/// TrajectoryFileError naming it.
Trajectory load_trajectory_file(const std::filesystem::path& file);

}  // namespace tlmp::hybrid
