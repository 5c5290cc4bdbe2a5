#pragma once
/// \file
/// The triangulation of the workspace (paper Sec. III): a constrained Delaunay triangulation
/// whose triangles respect the boundary, the holes and every region, as a value type with no
/// CGAL types. Triangles are the equivalence classes q = T(x).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/core/strong_id.hpp"

namespace tlmp::abstraction {

struct TriangleTag;
using TriangleId = core::StrongId<TriangleTag>;

enum class EdgeKind : std::uint8_t { Interior, Boundary, Hole };

/// A triangle: vertices counter-clockwise; edge i is opposite vertex i (from v[(i+1)%3] to
/// v[(i+2)%3]); neighbour[i] is the triangle across edge i, if any.
struct Triangle {
  std::array<std::uint32_t, 3> vertex{};
  std::array<std::optional<TriangleId>, 3> neighbour;
  std::array<EdgeKind, 3> edge_kind{};
  /// Index into Triangulation::label_sets(): the set of regions containing the interior.
  std::uint32_t label = 0;
  Point centroid = Point::Zero();
  double area = 0;
};

/// Where a point is, for `Triangulation::locate`.
struct Location {
  enum class Kind : std::uint8_t { Interior, OnEdge, OnVertex, Outside };
  Kind kind = Kind::Outside;
  /// The containing triangle (for points on an edge or vertex: the one with the smallest id
  /// among those containing it); empty when Outside.
  std::optional<TriangleId> triangle;
};

/// Statistics of `triangulate`.
struct TriangulationStats {
  double seconds_total = 0;
  double seconds_cgal = 0;  ///< CGAL's own share (insertion, refinement)
  std::size_t constraints = 0;
};

class Triangulation {
 public:
  std::size_t num_triangles() const { return triangles_.size(); }
  const std::vector<Point>& vertices() const { return vertices_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }
  const Triangle& triangle(TriangleId t) const { return triangles_.at(t.index()); }
  /// Region names (index = region index in the workspace).
  const std::vector<std::string>& region_names() const { return region_names_; }
  /// Distinct label sets (sorted region indices); label_sets()[0] is the empty set.
  const std::vector<std::vector<std::uint32_t>>& label_sets() const { return label_sets_; }
  /// The names of the regions containing triangle t.
  std::vector<std::string> label_names(TriangleId t) const;
  /// Whether the regions are pairwise disjoint.
  bool disjoint_regions() const { return disjoint_regions_; }
  /// Sum of the triangles' areas.
  double area() const;
  /// The triangle containing x, in expected O(1) through a uniform grid index built once.
  /// Points on a shared edge or vertex belong to the smallest-id triangle containing them.
  /// Exact for double inputs (filtered orientation predicates with an exact fall-back), so a
  /// point is OnEdge or OnVertex only when it lies exactly there.
  Location locate(const Point& x) const;

  /// Built by `triangulate` (and tests). Each triangle's centroid and area are recomputed from
  /// the vertices; throws std::invalid_argument for out-of-range indices or labels, a triangle
  /// that is not strictly counter-clockwise, or label_sets[0] not the empty set.
  Triangulation(std::vector<Point> vertices, std::vector<Triangle> triangles,
                std::vector<std::string> region_names,
                std::vector<std::vector<std::uint32_t>> label_sets, bool disjoint_regions);

 private:
  void build_locator();
  std::vector<Point> vertices_;
  std::vector<Triangle> triangles_;
  std::vector<std::string> region_names_;
  std::vector<std::vector<std::uint32_t>> label_sets_;
  bool disjoint_regions_ = true;
  // Uniform grid over the bounding box: cell → triangles overlapping it (CSR).
  Point grid_min_ = Point::Zero();
  double cell_size_ = 1;
  std::size_t grid_cols_ = 0, grid_rows_ = 0;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_triangles_;
};

/// Observation preservation (Sec. III), checked rather than assumed: for every triangle and
/// region of `w`, the vertices, edge midpoints and centroid all lie in the closed region when the
/// triangle's label holds the region, and none lies strictly inside it when the label does not
/// (up to a tolerance relative to the world's size). The first violation as a message naming
/// the triangle, the region and the point, or nothing. `triangulate` runs it on its output; the
/// verify module runs it on any triangulation. Region names are matched by position.
std::optional<std::string> observation_violation(const Triangulation& t, const Workspace& w);

/// Thrown when the triangulation cannot be observation preserving or refinement fails.
class TriangulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Constrained Delaunay triangulation of the free space with the boundary, the holes and every
/// region boundary (and their intersection points) as constraints; optional Delaunay
/// refinement (CGAL Mesh_2) that keeps the constraints. Observation preserving by construction
/// (Sec. III) and checked: every triangle's interior lies in exactly one set of regions.
/// Triangle and vertex ids are deterministic for a given input. Throws std::invalid_argument
/// for bad options (max_area or max_edge not positive, min_angle outside [0, 30]) or a
/// workspace without free space; TriangulationError if the check fails.
Triangulation triangulate(const Workspace& w, const MeshOptions& options,
                          TriangulationStats* stats = nullptr);

}  // namespace tlmp::abstraction
