// The checks of a world's numbers that need no geometry (value_checks.hpp).

#include "value_checks.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>

namespace tlmp::abstraction::detail {

bool within_range(const Point& p) {
  // Also false for NaN.
  return std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate;
}

void check_point(const Reporter& report, const std::string& path, const Point& p) {
  for (const double c : {p.x(), p.y()}) {
    if (!std::isfinite(c)) report.fail(path, "coordinate is not a finite number");
    if (std::abs(c) > kMaxCoordinate)
      report.fail(path, "coordinate " + number_text(c) + " is out of range (at most 1e9 in absolute value)");
  }
}

void check_mesh_values(const Reporter& report, const MeshOptions& m) {
  auto positive = [&](const std::optional<double>& value, const char* path) {
    if (!value) return;
    if (!std::isfinite(*value)) report.fail(path, "not a finite number");
    if (*value <= 0) report.fail(path, "must be positive, got " + number_text(*value));
  };
  positive(m.max_area, "mesh.max_area");
  positive(m.max_edge, "mesh.max_edge");
  if (!std::isfinite(m.min_angle) || m.min_angle < 0 || m.min_angle > kMaxMinAngle)
    report.fail("mesh.min_angle",
                "must be between 0 and 30 degrees (refinement is proven to terminate up to 20.7), got " +
                    number_text(m.min_angle));
}

void check_mesh_size(const Reporter& report, const Workspace& w) {
  // A triangle is at most max_area large, or, with max_edge, at most an equilateral one.
  if (!w.mesh.max_area && !w.mesh.max_edge) return;
  const double area = free_space_area(w);
  auto check = [&](const char* path, double bound, double triangle_area) {
    const double triangles = area / triangle_area;
    if (triangles <= kMaxTriangles) return;
    std::array<char, 32> count{};
    std::snprintf(count.data(), count.size(), "%.3g", triangles);
    report.fail(path, number_text(bound) + " is too small for this world: the mesh would need at least " +
                          count.data() + " triangles (at most 1e8)");
  };
  if (w.mesh.max_area) check("mesh.max_area", *w.mesh.max_area, *w.mesh.max_area);
  if (w.mesh.max_edge)
    check("mesh.max_edge", *w.mesh.max_edge, std::sqrt(3.0) / 4 * *w.mesh.max_edge * *w.mesh.max_edge);
}

}  // namespace tlmp::abstraction::detail
