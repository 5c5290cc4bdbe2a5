#pragma once
// The checks of a world's numbers that need no geometry: coordinates in range, the mesh
// options, and a mesh size that fits in memory. No CGAL here.

#include <string>

#include "messages.hpp"
#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::abstraction::detail {

/// Coordinates beyond this are a unit mistake, not a world (and keep exact arithmetic cheap).
inline constexpr double kMaxCoordinate = 1e9;
/// A mesh needing more triangles than this cannot be held in memory (~100 bytes a triangle).
inline constexpr double kMaxTriangles = 1e8;

/// Whether both coordinates are at most kMaxCoordinate in absolute value (false for NaN).
bool within_range(const Point& p);

/// Refuses a coordinate that is not finite or out of range.
void check_point(const Reporter& report, const std::string& path, const Point& p);

/// Refuses mesh options out of their ranges (positive bounds, min_angle in [0, kMaxMinAngle]).
void check_mesh_values(const Reporter& report, const MeshOptions& mesh);

/// Refuses a max_area or max_edge so small that the mesh of the free space would need more than
/// kMaxTriangles triangles.
void check_mesh_size(const Reporter& report, const Workspace& w);

}  // namespace tlmp::abstraction::detail
