// `triangulate`: the constrained Delaunay triangulation of the free space (paper Sec. III) with
// CGAL, and its conversion to the CGAL-free value type. This is the module's only translation
// unit that includes CGAL triangulation headers (one such file costs ~20 s and ~1 GB to build).
//
// Pipeline (docs/abstraction.md):
//   1. constraints: every ring of the free space, and every region's polygon as given, cut
//      at their exact crossings (constraint_segments);
//   2. domain: faces inside the free space (one exact point-in-polygon test per cell of faces
//      bounded by constraints), the others marked out of the domain;
//   3. optional refinement of the domain, keeping every constraint: with a size bound, a
//      lattice of seeds first, then Delaunay refinement (Mesh_2) with our own criteria;
//   4. conversion: vertices, counter-clockwise triangles, neighbours, edge kinds, label sets;
//   5. the observation-preservation check (Sec. III): every triangle inside or outside every
//      region as a whole, or TriangulationError.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Mesh_2/Face_badness.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "tlmp/abstraction/cgal_kernel.hpp"
#include "tlmp/abstraction/ring_bands.hpp"
#include "tlmp/abstraction/segment_grid.hpp"
#include "tlmp/abstraction/triangulation.hpp"

namespace tlmp::abstraction {

namespace {

// ---- the CGAL types (nothing of this leaves the file) ----

// Epick: exact predicates (filtered), double constructions. Region boundaries may cross each
// other and the walls, so the CDT has to insert intersection points. CGAL's intersection tags
// mean: Exact_intersections_tag is for kernels with an exact number type (Epeck), where the
// intersection point is computed exactly; Exact_predicates_tag is for Epick, where it is
// computed in double and snapped to an input endpoint within 4 ulp (and recomputed more
// precisely when the rounded point falls outside the two triangles it must lie in);
// No_constraint_intersection_tag would throw on the first crossing. With Epick the correct
// choice is therefore Exact_predicates_tag. The price is that a crossing constraint is bent by
// a few ulp at its intersection vertex, which is why the observation check below allows a
// tolerance of 1e-9 of the world's size.
using cgal::Epick;
using CgalPoint = cgal::IPoint;

struct FaceInfo {
  std::uint32_t cell = 0;      // connected set of faces not separated by a constraint
  std::uint32_t triangle = 0;  // id in the value type (domain faces only)
};

constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();

using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Epick>;
using Fb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Epick, CGAL::Delaunay_mesh_face_base_2<Epick>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Epick, Tds, CGAL::Exact_predicates_tag>;
using FaceHandle = Cdt::Face_handle;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

CgalPoint to_cgal(const Point& p) { return {p.x(), p.y()}; }
Point from_cgal(const CgalPoint& p) { return {p.x(), p.y()}; }

// ---- refinement criteria ----

/// Mesh_2 criteria with three bounds: a minimum angle (as CGAL's bound B on the squared sine of
/// the smallest angle: B = sin²(min_angle), 0.125 ≈ 20.7° being the largest for which
/// Ruppert/Shewchuk refinement provably terminates), a maximum edge length, and a maximum area.
/// CGAL's own Delaunay_mesh_size_criteria_2 only bounds the edge length; bounding the area by
/// the edge of the equilateral triangle of that area would also guarantee it, but would refine
/// about twice as much as needed, so the area is a criterion of its own here. A face violating
/// a size bound is imperatively bad (refined even near small input angles).
class MeshCriteria {
 public:
  using Quality = CGAL::Delaunay_mesh_size_criteria_2<Cdt>::Quality;  // (sine², size ratio)

  class Is_bad {
   public:
    Is_bad(double sine_bound, double edge_bound, double area_bound)
        : sine_bound_(sine_bound), edge_bound_(edge_bound), area_bound_(area_bound) {}

    CGAL::Mesh_2::Face_badness operator()(const Quality& q) const {
      if (q.size() > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      return q.sine() < sine_bound_ ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

    CGAL::Mesh_2::Face_badness operator()(const FaceHandle& f, Quality& q) const {
      const CgalPoint& a = f->vertex(0)->point();
      const CgalPoint& b = f->vertex(1)->point();
      const CgalPoint& c = f->vertex(2)->point();
      std::array<double, 3> squared = {CGAL::squared_distance(b, c), CGAL::squared_distance(c, a),
                                       CGAL::squared_distance(a, b)};
      std::sort(squared.begin(), squared.end());
      const double area = CGAL::area(a, b, c);
      q.second = 0;
      if (edge_bound_ > 0) q.second = std::max(q.second, squared[2] / (edge_bound_ * edge_bound_));
      if (area_bound_ > 0) q.second = std::max(q.second, area / area_bound_);
      if (q.size() > 1) {
        q.first = 1;
        return CGAL::Mesh_2::IMPERATIVELY_BAD;
      }
      // 2·area = |e1||e2| sin θ for the two longest edges, θ being the smallest angle.
      q.first = (4 * area * area) / (squared[2] * squared[1]);
      return q.sine() < sine_bound_ ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

   private:
    double sine_bound_, edge_bound_, area_bound_;
  };

  MeshCriteria(double sine_bound, double edge_bound, double area_bound)
      : sine_bound_(sine_bound), edge_bound_(edge_bound), area_bound_(area_bound) {}

  Is_bad is_bad_object() const { return {sine_bound_, edge_bound_, area_bound_}; }

 private:
  double sine_bound_, edge_bound_, area_bound_;
};

// kMaxMinAngle (workspace.hpp): a world with a 0.4° input angle still terminates at 34°, not at
// 35° (docs/abstraction.md), so 30° leaves a margin.

void check_options(const MeshOptions& options) {
  if (options.max_area && !(*options.max_area > 0 && std::isfinite(*options.max_area))) {
    throw std::invalid_argument("mesh: max_area must be a positive number");
  }
  if (options.max_edge && !(*options.max_edge > 0 && std::isfinite(*options.max_edge))) {
    throw std::invalid_argument("mesh: max_edge must be a positive number");
  }
  if (!(options.min_angle >= 0 && options.min_angle <= kMaxMinAngle)) {
    throw std::invalid_argument("mesh: min_angle must be between 0 and " +
                                std::to_string(static_cast<int>(kMaxMinAngle)) + " degrees");
  }
}

// ---- plain geometry with a tolerance (for the checks) ----

/// "Is x within the tolerance of the ring" for rings of any size: a SegmentGrid of the ring's
/// edges with about one cell per edge, and cells no smaller than the tolerance. (A scan of the
/// ring per query made converting a world with a 10^5-edge boundary quadratic: 138 s.)
SegmentGrid ring_nearness(const Polygon& ring, double tolerance) {
  std::vector<Segment> edges;
  edges.reserve(ring.size());
  Point lo = ring.front(), hi = ring.front();
  for (std::size_t i = 0; i < ring.size(); ++i) {
    edges.push_back({ring[i], ring[(i + 1) % ring.size()]});
    lo = lo.cwiseMin(ring[i]);
    hi = hi.cwiseMax(ring[i]);
  }
  const double side = std::ceil(std::sqrt(static_cast<double>(ring.size())));
  const Point cell = ((hi - lo) / std::max(side, 1.0)).cwiseMax(Point::Constant(tolerance));
  return SegmentGrid(std::move(edges), tolerance, SegmentGrid::Bound::Closed, cell);
}

enum class Side { Inside, Outside, Near };

/// Where a region's (closed) polygon is, with its bounding box for a quick rejection. A probe
/// reads only the ring's edges near it (a scan per probe made the observation check quadratic
/// in the ring's size): the nearness test is a SegmentGrid of the ring and the containment
/// test a RingBands, both giving a scan's exact answers.
struct RegionShape {
  std::vector<CgalPoint> cgal_ring;
  Point lo, hi;
  double tolerance;
  SegmentGrid near_ring;
  RingBands bands;

  RegionShape(const Polygon& polygon, double tolerance_)
      : tolerance(tolerance_),
        near_ring(ring_nearness(polygon, tolerance_)),
        bands(polygon) {
    lo = hi = polygon.front();
    for (const Point& p : polygon) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      cgal_ring.push_back(to_cgal(p));
    }
  }

  /// Near: within the tolerance of the ring (closed); otherwise inside or outside it.
  Side side(const Point& x) const {
    if ((x.array() < lo.array() - tolerance).any() || (x.array() > hi.array() + tolerance).any()) {
      return Side::Outside;
    }
    if (near_ring.near(x)) return Side::Near;
    return bands.contains(x) ? Side::Inside : Side::Outside;
  }

  /// Exact closed containment (CGAL's filtered predicates); nullopt when x is on the boundary.
  std::optional<bool> contains_exactly(const CgalPoint& x) const {
    if (x.x() < lo.x() || x.y() < lo.y() || x.x() > hi.x() || x.y() > hi.y()) return false;
    switch (CGAL::bounded_side_2(cgal_ring.begin(), cgal_ring.end(), x, Epick())) {
      case CGAL::ON_BOUNDED_SIDE: return true;
      case CGAL::ON_UNBOUNDED_SIDE: return false;
      default: return std::nullopt;
    }
  }
};

double world_tolerance(const Workspace& w) {
  Point lo = Point::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  auto extend = [&](const Polygon& ring) {
    for (const Point& p : ring) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  };
  extend(w.boundary);
  for (const PolygonWithHoles& piece : w.free_space) extend(piece.outer);
  return 1e-9 * (hi - lo).norm();
}

// ---- building the CDT ----

/// Inserts the constraints as the workspace's non-crossing pieces (constraint_segments): each
/// crossing of region, hole and boundary edges is the exact point rounded once, so it lies on
/// an axis-parallel edge exactly and within half an ulp of any other. Left to the CDT, each
/// crossing was constructed in doubles from the pieces at hand, up to a few ulps off both edges:
/// the edges were bent, and on five worlds of the random campaign (seeds 338, 351, 430, 836,
/// 845; overlapping rectangles crossing holes) Delaunay refinement then failed an assertion in
/// CGAL, made a flat triangle or did not stop. The pieces go in edge by edge, in the order the
/// rings were inserted before, so that worlds without crossings keep their triangulation.
///
/// Each point is located from a vertex already inserted near it (the last one in its cell of
/// a coarse grid, else in a neighbouring cell, else the last vertex) instead of from CGAL's
/// default start, whose walk crosses the triangulation and made the insertion quadratic in the
/// number of obstacles. A point inside a face or on a vertex has one location whatever the
/// walk; on an edge or outside the hull the face found depends on the walk, so those few points
/// are located the old way, and the triangulation is the one the default start gives.
class NearbyVertices {
 public:
  NearbyVertices(const std::vector<ConstraintSegment>& segments) {
    if (segments.empty()) return;
    lo_ = hi_ = segments[0][0];
    for (const ConstraintSegment& s : segments) {
      for (const Point& p : s) {
        lo_ = lo_.cwiseMin(p);
        hi_ = hi_.cwiseMax(p);
      }
    }
    const Point extent = hi_ - lo_;
    side_ = std::sqrt(extent.x() * extent.y() / static_cast<double>(segments.size()));
    if (!(side_ > 0) || !std::isfinite(side_)) side_ = std::max({extent.x(), extent.y(), 1.0});
    constexpr double kMaxCells = 1 << 11;  // per axis
    cols_ = static_cast<std::size_t>(std::min(kMaxCells, std::floor(extent.x() / side_) + 1));
    rows_ = static_cast<std::size_t>(std::min(kMaxCells, std::floor(extent.y() / side_) + 1));
    cells_.assign(cols_ * rows_, Cdt::Vertex_handle());
  }

  /// A face near p to start its location from (null: CGAL's default start).
  FaceHandle hint(const Point& p) const {
    if (cells_.empty()) return last_ != Cdt::Vertex_handle() ? last_->face() : FaceHandle();
    const auto [i, j] = cell(p);
    for (std::size_t r = 0; r <= kReach; ++r) {
      for (std::size_t y = j >= r ? j - r : 0; y <= std::min(j + r, rows_ - 1); ++y) {
        for (std::size_t x = i >= r ? i - r : 0; x <= std::min(i + r, cols_ - 1); ++x) {
          if (const Cdt::Vertex_handle v = cells_[y * cols_ + x]; v != Cdt::Vertex_handle()) return v->face();
        }
      }
    }
    return last_ != Cdt::Vertex_handle() ? last_->face() : FaceHandle();
  }

  void add(Cdt::Vertex_handle v, const Point& p) {
    last_ = v;
    if (cells_.empty()) return;
    const auto [i, j] = cell(p);
    cells_[j * cols_ + i] = v;
  }

 private:
  static constexpr std::size_t kReach = 2;

  std::pair<std::size_t, std::size_t> cell(const Point& p) const {
    const auto along = [&](double v, double origin, std::size_t n) {
      const double c = std::floor((v - origin) / side_);
      return c <= 0 ? std::size_t{0} : std::min(static_cast<std::size_t>(c), n - 1);
    };
    return {along(p.x(), lo_.x(), cols_), along(p.y(), lo_.y(), rows_)};
  }

  Point lo_ = Point::Zero(), hi_ = Point::Zero();
  double side_ = 1;
  std::size_t cols_ = 0, rows_ = 0;
  std::vector<Cdt::Vertex_handle> cells_;
  Cdt::Vertex_handle last_;
};

Cdt::Vertex_handle insert_near(Cdt& cdt, NearbyVertices& nearby, const Point& x) {
  const CgalPoint p = to_cgal(x);
  Cdt::Locate_type type;
  int index = 0;
  const FaceHandle face = cdt.locate(p, type, index, nearby.hint(x));
  const Cdt::Vertex_handle v = type == Cdt::FACE || type == Cdt::VERTEX ? cdt.insert(p, type, face, index)
                                                                        : cdt.insert(p);
  nearby.add(v, x);
  return v;
}

void insert_constraints(Cdt& cdt, const Workspace& w) {
  const std::vector<ConstraintSegment> segments = constraint_segments(w);
  NearbyVertices nearby(segments);
  for (const ConstraintSegment& s : segments) {
    const Cdt::Vertex_handle a = insert_near(cdt, nearby, s[0]);
    const Cdt::Vertex_handle b = insert_near(cdt, nearby, s[1]);
    cdt.insert_constraint(a, b);
  }
}

std::size_t input_edges(const Workspace& w) {
  std::size_t edges = 0;
  for (const PolygonWithHoles& piece : w.free_space) {
    edges += piece.outer.size();
    for (const Polygon& hole : piece.holes) edges += hole.size();
  }
  for (const Region& r : w.regions) edges += r.polygon.size();
  return edges;
}

/// Numbers the connected sets of finite faces that no constrained edge separates, in
/// face-iteration order; returns the faces of each cell.
std::vector<std::vector<FaceHandle>> find_cells(Cdt& cdt, bool domain_only) {
  for (FaceHandle f : cdt.all_face_handles()) f->info().cell = kNoIndex;
  std::vector<std::vector<FaceHandle>> cells;
  for (FaceHandle start : cdt.finite_face_handles()) {
    if (start->info().cell != kNoIndex || (domain_only && !start->is_in_domain())) continue;
    const auto id = static_cast<std::uint32_t>(cells.size());
    std::vector<FaceHandle>& cell = cells.emplace_back();
    start->info().cell = id;
    cell.push_back(start);
    for (std::size_t k = 0; k < cell.size(); ++k) {
      const FaceHandle f = cell[k];
      for (int i = 0; i < 3; ++i) {
        const FaceHandle g = f->neighbor(i);
        if (f->is_constrained(i) || cdt.is_infinite(g) || g->info().cell != kNoIndex) continue;
        g->info().cell = id;
        cell.push_back(g);
      }
    }
  }
  return cells;
}

double face_area(FaceHandle f) {
  return CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
}

CgalPoint centroid(FaceHandle f) {
  return CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
}

/// The first answer `decide` gives for a face of the cell, trying the faces by decreasing area:
/// the largest face's centroid is the point farthest from rounding trouble, the others are
/// fall-backs (sorted only then) when `decide` cannot tell, i.e. the point lies exactly on a
/// polygon.
template <class Decide>
auto decide_cell(const std::vector<FaceHandle>& cell, FaceHandle largest, Decide decide)
    -> decltype(decide(centroid(cell[0]))) {
  if (auto answer = decide(centroid(largest))) return answer;
  std::vector<FaceHandle> by_area = cell;
  std::stable_sort(by_area.begin(), by_area.end(),
                   [](FaceHandle a, FaceHandle b) { return face_area(a) > face_area(b); });
  for (FaceHandle f : by_area) {
    if (auto answer = decide(centroid(f))) return answer;
  }
  return {};
}

FaceHandle largest_face(const std::vector<FaceHandle>& cell) {
  return *std::max_element(cell.begin(), cell.end(),
                           [](FaceHandle a, FaceHandle b) { return face_area(a) < face_area(b); });
}

/// The free space's rings for exact point tests, each piece's holes indexed by a uniform grid
/// of their bounding boxes: a point strictly outside a ring's bounding box is strictly outside
/// the ring, so only the holes whose boxes cover the point's cell are tested, in their order —
/// the answers of testing every ring, at a cost independent of the number of holes.
class FreeSpaceRings {
 public:
  explicit FreeSpaceRings(const Workspace& w) {
    for (const PolygonWithHoles& piece : w.free_space) {
      Piece& out = pieces_.emplace_back();
      out.outer = ring_of(piece.outer);
      for (const Polygon& hole : piece.holes) out.holes.push_back(ring_of(hole));
      index(out);
    }
  }

  /// Exact test of the closed free space; nullopt when x is on one of its rings.
  std::optional<bool> contains(const CgalPoint& x) const {
    bool inside = false;
    for (const Piece& piece : pieces_) {
      // Ring 0 is the outer boundary (x must be inside), the others are holes (x must not be).
      const auto outer = side(piece.outer, x);
      if (outer == CGAL::ON_BOUNDARY) return std::nullopt;
      if (outer != CGAL::ON_BOUNDED_SIDE) continue;
      bool in_hole = false;
      for (const std::uint32_t h : piece.candidates(x)) {
        const auto s = side(piece.holes[h], x);
        if (s == CGAL::ON_BOUNDARY) return std::nullopt;
        if (s == CGAL::ON_BOUNDED_SIDE) {
          in_hole = true;
          break;
        }
      }
      if (!in_hole) inside = true;
    }
    return inside;
  }

 private:
  struct Ring {
    std::vector<CgalPoint> points;
    double lo_x, lo_y, hi_x, hi_y;  ///< the bounding box
  };
  struct Piece {
    Ring outer;
    std::vector<Ring> holes;
    double lo_x = 0, lo_y = 0, cell = 1;  ///< the grid over the outer ring's box
    std::size_t nx = 0, ny = 0;
    std::vector<std::uint32_t> first;  ///< CSR: the holes of cell (i, j) in increasing order
    std::vector<std::uint32_t> hole_ids;

    std::size_t column(double x) const {
      const double c = std::floor((x - lo_x) / cell);
      return c <= 0 ? 0 : std::min(static_cast<std::size_t>(c), nx - 1);
    }
    std::size_t row(double y) const {
      const double c = std::floor((y - lo_y) / cell);
      return c <= 0 ? 0 : std::min(static_cast<std::size_t>(c), ny - 1);
    }
    std::span<const std::uint32_t> candidates(const CgalPoint& x) const {
      if (nx == 0) return {};
      const std::size_t k = row(x.y()) * nx + column(x.x());
      return {hole_ids.data() + first[k], hole_ids.data() + first[k + 1]};
    }
  };

  static Ring ring_of(const Polygon& polygon) {
    Ring ring{{}, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
              -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const Point& p : polygon) {
      ring.points.push_back(to_cgal(p));
      ring.lo_x = std::min(ring.lo_x, p.x());
      ring.lo_y = std::min(ring.lo_y, p.y());
      ring.hi_x = std::max(ring.hi_x, p.x());
      ring.hi_y = std::max(ring.hi_y, p.y());
    }
    return ring;
  }

  static CGAL::Bounded_side side(const Ring& ring, const CgalPoint& x) {
    if (x.x() < ring.lo_x || x.x() > ring.hi_x || x.y() < ring.lo_y || x.y() > ring.hi_y) {
      return CGAL::ON_UNBOUNDED_SIDE;
    }
    return CGAL::bounded_side_2(ring.points.begin(), ring.points.end(), x, Epick());
  }

  /// About one hole per cell over the outer ring's box. The cell of a coordinate is monotone in
  /// it (rounded subtraction and division are), so a point inside a hole's box lies in a cell
  /// the box was entered in, and one outside the outer box is rejected before the grid.
  static void index(Piece& piece) {
    if (piece.holes.empty()) return;
    const double width = std::max(piece.outer.hi_x - piece.outer.lo_x, 0.0);
    const double height = std::max(piece.outer.hi_y - piece.outer.lo_y, 0.0);
    const double area = std::max(width * height, std::numeric_limits<double>::min());
    piece.cell = std::sqrt(area / static_cast<double>(piece.holes.size()));
    if (!(piece.cell > 0) || !std::isfinite(piece.cell)) piece.cell = 1;
    piece.lo_x = piece.outer.lo_x;
    piece.lo_y = piece.outer.lo_y;
    constexpr double kMaxSide = 1 << 12;
    piece.nx = static_cast<std::size_t>(std::min(kMaxSide, std::floor(width / piece.cell) + 1));
    piece.ny = static_cast<std::size_t>(std::min(kMaxSide, std::floor(height / piece.cell) + 1));
    std::vector<std::uint32_t> count(piece.nx * piece.ny + 1, 0);
    const auto for_cells = [&](const Ring& hole, auto&& f) {
      for (std::size_t j = piece.row(hole.lo_y); j <= piece.row(hole.hi_y); ++j) {
        for (std::size_t i = piece.column(hole.lo_x); i <= piece.column(hole.hi_x); ++i) f(j * piece.nx + i);
      }
    };
    for (const Ring& hole : piece.holes) for_cells(hole, [&](std::size_t k) { ++count[k + 1]; });
    for (std::size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
    piece.first = count;
    piece.hole_ids.resize(count.back());
    for (std::uint32_t h = 0; h < piece.holes.size(); ++h) {
      for_cells(piece.holes[h], [&](std::size_t k) { piece.hole_ids[count[k]++] = h; });
    }
  }

  std::vector<Piece> pieces_;
};

/// Marks the faces inside the free space: every cell lies wholly inside or outside (its rings
/// are constraints), so one exact test of a representative face decides the cell. Cells whose
/// every face centroid lies exactly on a ring (slivers of zero area) are left out.
void mark_domain(Cdt& cdt, const Workspace& w) {
  const FreeSpaceRings rings(w);
  for (FaceHandle f : cdt.all_face_handles()) f->set_in_domain(false);
  for (const auto& cell : find_cells(cdt, false)) {
    const bool in_domain =
        decide_cell(cell, largest_face(cell), [&](const CgalPoint& x) { return rings.contains(x); })
            .value_or(false);
    for (FaceHandle f : cell) f->set_in_domain(in_domain);
  }
}

/// Constraints outside the domain (parts of regions in holes or beyond the boundary) would be
/// split by the refinement's conforming step for nothing: they are made ordinary edges first.
/// They never border a domain face, so the flips this causes stay outside the domain.
void drop_constraints_outside_domain(Cdt& cdt) {
  std::vector<std::pair<Cdt::Vertex_handle, Cdt::Vertex_handle>> outside;
  for (const Cdt::Edge& e : cdt.finite_edges()) {
    const FaceHandle f = e.first, g = f->neighbor(e.second);
    if (f->is_constrained(e.second) && !f->is_in_domain() && !g->is_in_domain()) {
      outside.emplace_back(f->vertex(Cdt::cw(e.second)), f->vertex(Cdt::ccw(e.second)));
    }
  }
  for (const auto& [a, b] : outside) {
    FaceHandle f;
    int i = 0;
    if (cdt.is_edge(a, b, f, i) && f->is_constrained(i)) cdt.remove_constrained_edge(f, i);
  }
}

/// The constrained edges of the CDT.
std::vector<Segment> constrained_segments(const Cdt& cdt) {
  std::vector<Segment> segments;
  for (const Cdt::Edge& e : cdt.finite_edges()) {
    if (!e.first->is_constrained(e.second)) continue;
    segments.push_back({from_cgal(e.first->vertex(Cdt::cw(e.second))->point()),
                        from_cgal(e.first->vertex(Cdt::ccw(e.second))->point())});
  }
  return segments;
}

/// With a size bound, Delaunay refinement from the coarse CDT would insert every vertex one by
/// one while nearly every face is in its bad-face queue (a balanced tree keyed by the faces'
/// points: the cost at 10^6 triangles). Instead the domain is first seeded with a triangular
/// lattice whose equilateral triangles already satisfy every bound (spacing 0.9 h, h the edge
/// of the equilateral triangle of area max_area, or max_edge), kept half a spacing away from
/// every constraint, and inserted in bulk (spatially sorted); refinement then only has the
/// band along the constraints to mend. Returns the number of seeds.
std::size_t seed_lattice(Cdt& cdt, const MeshOptions& options) {
  double h = std::numeric_limits<double>::infinity();
  if (options.max_area) h = std::sqrt(4 * *options.max_area / std::sqrt(3.0));
  if (options.max_edge) h = std::min(h, *options.max_edge);
  if (!std::isfinite(h)) return 0;
  const double spacing = 0.9 * h;
  Point lo = Point::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (FaceHandle f : cdt.finite_face_handles()) {
    if (!f->is_in_domain()) continue;
    for (int i = 0; i < 3; ++i) {
      lo = lo.cwiseMin(from_cgal(f->vertex(i)->point()));
      hi = hi.cwiseMax(from_cgal(f->vertex(i)->point()));
    }
  }
  if (!lo.allFinite()) return 0;
  // "Is a constraint closer than half a spacing" (strictly), on cells of that clearance.
  const SegmentGrid constraints(constrained_segments(cdt), spacing / 2, SegmentGrid::Bound::Open,
                                Point::Constant(spacing / 2));
  std::vector<CgalPoint> seeds;
  FaceHandle hint;
  const double row_height = spacing * std::sqrt(3.0) / 2;
  const auto rows = static_cast<std::size_t>((hi.y() - lo.y()) / row_height) + 1;
  const auto cols = static_cast<std::size_t>((hi.x() - lo.x()) / spacing) + 1;
  for (std::size_t j = 0; j <= rows; ++j) {
    const double y = lo.y() + static_cast<double>(j) * row_height;
    const double shift = (j % 2 == 0) ? 0.0 : spacing / 2;
    for (std::size_t i = 0; i <= cols; ++i) {
      const Point x(lo.x() + shift + static_cast<double>(i) * spacing, y);
      const CgalPoint p = to_cgal(x);
      hint = cdt.locate(p, hint);
      if (cdt.is_infinite(hint) || !hint->is_in_domain() || constraints.near(x)) continue;
      seeds.push_back(p);
    }
  }
  cdt.insert(seeds.begin(), seeds.end());
  return seeds.size();
}

/// The most vertices refinement may create: 20 times what the size bounds ask for (a triangle
/// of area max_area, or equilateral with side max_edge, per unit of free area), plus 10^5 for
/// what the angle bound and the constraints add. With a min_angle, a small angle between two
/// constraints makes Delaunay refinement add vertices in inverse proportion to it (about 5·10^5
/// for 0.001° at 30°), and refinement is proven to terminate only up to 20.7°: the limit keeps
/// such a world from taking minutes and gigabytes, or from never ending.
std::size_t refinement_vertex_limit(const MeshOptions& options, double free_area, std::size_t initial) {
  double wanted = 0;
  if (options.max_area) wanted = std::max(wanted, free_area / *options.max_area);
  if (options.max_edge) wanted = std::max(wanted, free_area / (0.433 * *options.max_edge * *options.max_edge));
  return initial + static_cast<std::size_t>(std::min(20 * wanted, 1e9)) + 100'000;
}

std::string point_text(const Point& x) {
  std::ostringstream out;
  out.precision(17);
  out << '(' << x.x() << ", " << x.y() << ')';
  return out.str();
}

/// Where a runaway refinement is: its shortest constrained edge, the gap or angle it splits.
std::string where_refinement_concentrates(const Cdt& cdt) {
  double shortest = std::numeric_limits<double>::infinity();
  Point at = Point::Zero();
  for (const Cdt::Edge& e : cdt.finite_edges()) {
    if (!e.first->is_constrained(e.second)) continue;
    const Point a = from_cgal(e.first->vertex(Cdt::cw(e.second))->point());
    const Point b = from_cgal(e.first->vertex(Cdt::ccw(e.second))->point());
    if ((b - a).norm() < shortest) {
      shortest = (b - a).norm();
      at = (a + b) / 2;
    }
  }
  std::ostringstream text;
  text.precision(3);
  text << "its shortest constraint piece is " << shortest << " long, at " << point_text(at);
  return text.str();
}

void refine(Cdt& cdt, const MeshOptions& options, double free_area) {
  const double sine = std::sin(options.min_angle * std::numbers::pi / 180);
  MeshCriteria criteria(sine * sine, options.max_edge.value_or(0), options.max_area.value_or(0));
  const std::size_t limit = refinement_vertex_limit(options, free_area, cdt.number_of_vertices());
  try {
    CGAL::Delaunay_mesher_2<Cdt, MeshCriteria> mesher(cdt, criteria);
    // The domain is given by our marks (domain_specified = true): without them Mesh_2 would
    // treat every region boundary as a wall and leave out the regions nested inside others.
    mesher.init(/*domain_specified=*/true);
    while (mesher.step_by_step_refine_mesh()) {
      if (cdt.number_of_vertices() > limit) {
        throw TriangulationError("mesh refinement stopped at its vertex limit: more than " +
                                 std::to_string(limit) +
                                 " vertices (20 times what the size bounds ask for, plus 10^5); " +
                                 where_refinement_concentrates(cdt) +
                                 ": region or hole edges that nearly touch, or meet at a small "
                                 "angle, make refinement add vertices in inverse proportion to "
                                 "the gap or the angle; move them apart or together, or use a "
                                 "smaller min_angle");
      }
    }
  } catch (const CGAL::Failure_exception& e) {
    // Seen (an assertion of Refine_edges.h) when the CDT constructed constraint crossings
    // itself, in doubles, bending the constraints by ulps; since the crossings are exact
    // (constraint_segments) no world is known to reach it, but an assertion inside CGAL must
    // still be an error of this input, not an abort.
    throw TriangulationError(
        "mesh refinement failed (CGAL: " + e.expression() + " in " + e.filename() + ":" +
        std::to_string(e.line_number()) +
        "): region or hole edges cross or overlap too close to one another for refinement with "
        "rounded crossing points; triangulate without mesh options, or move those edges apart");
  }
}

// ---- conversion to the value type ----

struct LabelTable {
  std::map<std::vector<std::uint32_t>, std::uint32_t> ids{{{}, 0}};
  std::vector<std::vector<std::uint32_t>> sets{{}};

  std::uint32_t id(const std::vector<std::uint32_t>& set) {
    auto [it, inserted] = ids.emplace(set, static_cast<std::uint32_t>(sets.size()));
    if (inserted) sets.push_back(set);
    return it->second;
  }
};

/// The regions containing the cell, by exact tests of a face centroid (decide_cell). A cell
/// whose every centroid lies on the region's boundary has no interior: counted as inside.
std::vector<std::uint32_t> cell_label(const std::vector<FaceHandle>& cell,
                                      const std::vector<RegionShape>& regions) {
  std::vector<std::uint32_t> label;
  const FaceHandle largest = largest_face(cell);
  for (std::uint32_t r = 0; r < regions.size(); ++r) {
    const auto inside =
        decide_cell(cell, largest, [&](const CgalPoint& x) { return regions[r].contains_exactly(x); });
    if (inside.value_or(true)) label.push_back(r);
  }
  return label;
}

bool on_ring(const Point& a, const Point& b, const SegmentGrid& ring) {
  return ring.near(a) && ring.near(b) && ring.near((a + b) / 2);
}

Triangulation convert(Cdt& cdt, const Workspace& w, const std::vector<RegionShape>& regions,
                      double tolerance) {
  const auto cells = find_cells(cdt, true);
  LabelTable labels;
  std::vector<std::uint32_t> cell_labels;
  for (const auto& cell : cells) cell_labels.push_back(labels.id(cell_label(cell, regions)));

  for (auto v : cdt.all_vertex_handles()) v->info() = kNoIndex;
  const SegmentGrid boundary = ring_nearness(w.boundary, tolerance);
  std::vector<Point> vertices;
  std::uint32_t next_triangle = 0;
  for (FaceHandle f : cdt.finite_face_handles()) {
    if (!f->is_in_domain()) continue;
    f->info().triangle = next_triangle++;
    for (int i = 0; i < 3; ++i) {
      auto v = f->vertex(i);
      if (v->info() != kNoIndex) continue;
      v->info() = static_cast<std::uint32_t>(vertices.size());
      vertices.push_back(from_cgal(v->point()));
    }
  }

  std::vector<Triangle> triangles;
  triangles.reserve(next_triangle);
  for (FaceHandle f : cdt.finite_face_handles()) {
    if (!f->is_in_domain()) continue;
    Triangle& t = triangles.emplace_back();
    for (int i = 0; i < 3; ++i) t.vertex[i] = f->vertex(i)->info();  // CGAL faces are CCW
    for (int i = 0; i < 3; ++i) {
      const FaceHandle g = f->neighbor(i);
      if (!cdt.is_infinite(g) && g->is_in_domain()) {
        t.neighbour[i] = TriangleId(g->info().triangle);
        t.edge_kind[i] = EdgeKind::Interior;
      } else {
        const Point& a = vertices[t.vertex[(i + 1) % 3]];
        const Point& b = vertices[t.vertex[(i + 2) % 3]];
        t.edge_kind[i] = on_ring(a, b, boundary) ? EdgeKind::Boundary : EdgeKind::Hole;
      }
    }
    t.label = cell_labels[f->info().cell];
  }

  std::vector<std::string> names;
  for (const Region& r : w.regions) names.push_back(r.name);
  // Regions are disjoint for the planner iff no triangle carries two of them.
  const bool disjoint = std::none_of(labels.sets.begin(), labels.sets.end(),
                                     [](const auto& set) { return set.size() > 1; });
  return Triangulation(std::move(vertices), std::move(triangles), std::move(names),
                       std::move(labels.sets), disjoint);
}

/// The first triangle whose probe points contradict its label (see observation_violation).
std::optional<std::string> first_violation(const Triangulation& t,
                                           const std::vector<RegionShape>& regions,
                                           const std::vector<std::string>& names) {
  for (std::size_t id = 0; id < t.num_triangles(); ++id) {
    const Triangle& tri = t.triangles()[id];
    const auto& label = t.label_sets()[tri.label];
    std::array<Point, 7> probes;
    for (int i = 0; i < 3; ++i) {
      probes[i] = t.vertices()[tri.vertex[i]];
      probes[3 + i] = (t.vertices()[tri.vertex[(i + 1) % 3]] + t.vertices()[tri.vertex[(i + 2) % 3]]) / 2;
    }
    probes[6] = tri.centroid;
    for (std::uint32_t r = 0; r < regions.size(); ++r) {
      const bool labelled = std::binary_search(label.begin(), label.end(), r);
      const Side forbidden = labelled ? Side::Outside : Side::Inside;
      for (const Point& p : probes) {
        if (regions[r].side(p) != forbidden) continue;
        return "triangulation is not observation preserving: triangle " + std::to_string(id) +
               (labelled ? " is labelled " : " is not labelled ") + names[r] + " but its point " +
               point_text(p) + " is " + (labelled ? "outside" : "inside") + " the region";
      }
    }
  }
  return std::nullopt;
}

std::vector<RegionShape> region_shapes(const Workspace& w, double tolerance) {
  std::vector<RegionShape> regions;
  for (const Region& r : w.regions) {
    if (r.polygon.size() < 3) throw std::invalid_argument("triangulate: region " + r.name + " has no polygon");
    regions.emplace_back(r.polygon, tolerance);
  }
  return regions;
}

std::vector<std::string> region_names(const Workspace& w) {
  std::vector<std::string> names;
  for (const Region& r : w.regions) names.push_back(r.name);
  return names;
}

}  // namespace

Triangulation triangulate(const Workspace& w, const MeshOptions& options, TriangulationStats* stats) {
  const auto start = Clock::now();
  check_options(options);
  if (w.free_space.empty()) {
    throw std::invalid_argument(
        "triangulate: the workspace has no free space (build it with make_workspace or load_world)");
  }
  const double tolerance = world_tolerance(w);
  const std::vector<RegionShape> regions = region_shapes(w, tolerance);

  double cgal_seconds = 0;
  Cdt cdt;
  auto cgal_start = Clock::now();
  // The regions as given rather than clipped: the clipped polygons' vertices on the walls are
  // rounded intersection points lying an ulp off the wall, which would make sliver triangles
  // between two almost identical constraints. The original edges cross the walls at points
  // computed once; their parts outside the free space disappear with the outside faces.
  insert_constraints(cdt, w);
  cgal_seconds += seconds_since(cgal_start);

  mark_domain(cdt, w);
  if (options.refines()) {
    cgal_start = Clock::now();
    drop_constraints_outside_domain(cdt);
    // Seeds fall inside domain cells only, so the cells and their marks are recomputed as such.
    if (seed_lattice(cdt, options) > 0) mark_domain(cdt, w);
    refine(cdt, options, free_space_area(w));
    cgal_seconds += seconds_since(cgal_start);
  }

  Triangulation result = [&] {
    try {
      return convert(cdt, w, regions, tolerance);
    } catch (const std::invalid_argument& e) {
      // A refined triangle flat in doubles (its vertices rounded onto a line).
      throw TriangulationError(std::string("the triangulation has a degenerate triangle (") + e.what() +
                               "): constraint crossings too close to one another; try other mesh options");
    }
  }();
  if (auto violation = first_violation(result, regions, region_names(w))) {
    throw TriangulationError(*violation);
  }
  if (stats) {
    stats->seconds_total = seconds_since(start);
    stats->seconds_cgal = cgal_seconds;
    stats->constraints = input_edges(w);
  }
  return result;
}

std::optional<std::string> observation_violation(const Triangulation& t, const Workspace& w) {
  if (t.region_names().size() != w.regions.size()) {
    return "the triangulation has " + std::to_string(t.region_names().size()) +
           " regions, the workspace " + std::to_string(w.regions.size());
  }
  return first_violation(t, region_shapes(w, world_tolerance(w)), region_names(w));
}

}  // namespace tlmp::abstraction
