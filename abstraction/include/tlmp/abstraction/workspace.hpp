#pragma once
/// \file
/// The workspace P of the paper (Sec. II): a polygonal boundary with holes, regions of interest
/// that are the atomic propositions, an initial point and mesh options, read from the JSON world
/// files of docs/worlds.md and validated strictly.

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tlmp::abstraction {

using Point = Eigen::Vector2d;
/// A simple polygon, vertices in counter-clockwise order after loading (input may be either).
using Polygon = std::vector<Point>;

/// A polygon with holes (outer counter-clockwise, holes clockwise), the shape of a piece of free
/// space or of a clipped region.
struct PolygonWithHoles {
  Polygon outer;
  std::vector<Polygon> holes;
};

/// The half-plane a·x + b ≤ 0 (the paper's P_i = ∩_k {x : a_ik·x + b_ik ≤ 0}).
struct HalfPlane {
  Eigen::Vector2d a;
  double b = 0;
};

/// An area of interest: an atomic proposition π_i with its set P_i (Sec. II). Regions are
/// closed sets; they may be non-convex and may overlap (then a point has several labels).
struct Region {
  std::string name;
  /// The region as given (a polygon, or the polygon of the half-plane intersection within the
  /// bounding box of the boundary, which make_workspace recomputes from the half-planes).
  Polygon polygon;
  /// The half-planes when the region was given that way (empty otherwise).
  std::vector<HalfPlane> halfplanes;
  /// The region clipped to the free space (non-empty after validation).
  std::vector<PolygonWithHoles> in_free_space;
};

/// The largest accepted min_angle, in degrees, for the world file, `triangulate` and the command
/// line alike. Delaunay refinement is proven to terminate up to about 20.7° (CGAL's default
/// bound); up to 30° it does in practice (docs/abstraction.md), beyond we refuse rather than risk
/// running forever.
inline constexpr double kMaxMinAngle = 30;

/// Mesh options (`"mesh"` in the world file; the command line may override them).
struct MeshOptions {
  /// Refine until no triangle is larger (absent: no area bound).
  std::optional<double> max_area;
  /// Refine until no edge is longer (absent: no length bound).
  std::optional<double> max_edge;
  /// Minimum angle in degrees for Delaunay refinement (0: none; at most kMaxMinAngle).
  double min_angle = 0;
  /// Any refinement requested at all.
  bool refines() const { return max_area || max_edge || min_angle > 0; }
};

struct Workspace {
  std::string name;
  Polygon boundary;
  std::vector<Polygon> holes;
  std::vector<Region> regions;
  std::optional<Point> initial;
  MeshOptions mesh;
  /// The boundary minus the union of the holes (CGAL Boolean set operations), computed by the
  /// loader: one or more polygons with holes.
  std::vector<PolygonWithHoles> free_space;
  /// Whether the regions are pairwise disjoint (interiors do not overlap): the paper's case,
  /// where the translator may treat the propositions as mutually exclusive.
  bool disjoint_regions = true;
};

/// Bad world file: the message is `SOURCE: FIELD PATH: what is wrong` (e.g.
/// `world.json: regions[2].polygon[3]: repeated consecutive vertex`), or SOURCE:LINE:COLUMN for
/// JSON syntax errors. The CLI prints it after `tlmp: error: ` with exit status 2.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses and validates a world given as JSON text; `source` names it in messages.
Workspace parse_world(std::string_view json_text, std::string_view source);
/// Reads and validates a world file.
Workspace load_world(const std::filesystem::path& file);

/// Builds a workspace from values (for generators and tests), with the same validation and
/// free-space computation as the loader (polygons come back counter-clockwise); `source` names
/// it in messages, whose field paths are those of the world file (docs/worlds.md).
Workspace make_workspace(Workspace input, std::string_view source = "workspace");

/// The workspace as a world file (docs/worlds.md) that parse_world reads back to the same
/// workspace: name, boundary, holes, regions (polygon, or half-planes when given so), initial
/// point and mesh options, doubles in their shortest round-trip form.
std::string world_to_json(const Workspace& w);

/// The area of the free space.
double free_space_area(const Workspace& w);

/// Whether the point lies in the closed set of the region (boundary included), by its original
/// polygon or half-planes intersected with the free space.
bool region_contains(const Workspace& w, std::size_t region, const Point& x);

/// A straight constraint of the triangulation, from [0] to [1].
using ConstraintSegment = std::array<Point, 2>;

/// The edges of the free space's rings and of the regions' polygons (as given, not clipped) cut
/// into pieces that meet only at their endpoints: every crossing, touching vertex and collinear
/// overlap is found and computed exactly, once (CGAL's surface sweep with exact constructions),
/// and the new vertices are rounded to doubles only then: edges through one crossing share one
/// vertex, and a crossing of an axis-parallel edge lies on it exactly. Input vertices are kept
/// as given; overlapping edges become one piece. The pieces come in the order of the edges (the
/// free space's rings, then the regions', each ring from its first vertex) and run along them.
/// Rounding can leave two pieces crossing within an ulp, which the triangulation resolves.
std::vector<ConstraintSegment> constraint_segments(const Workspace& w);

/// Whether the point lies in the closed free space.
bool free_space_contains(const Workspace& w, const Point& x);

}  // namespace tlmp::abstraction
