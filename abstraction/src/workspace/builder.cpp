// The workspace P of the paper (Sec. II) built from a world's values: the rings checked (simple,
// apart, nested), the half-plane regions made polygons, the free space (the boundary minus the
// holes) and each region's part in it by CGAL's Boolean set operations where a plain answer
// does not settle it, and whether the regions overlap. The one translation unit of the loader
// with CGAL's Boolean set operations (the JSON part is in world_json.cpp, the checks that need
// no geometry in names.cpp and value_checks.cpp).
//
// Exactness: every geometric decision (simplicity, containment, emptiness, overlap) is exact:
// filtered predicates on the input doubles, the exact-constructions kernel (Epeck) wherever new
// points arise (Boolean operations, half-plane intersections). Only the results handed back in
// the Workspace (free space, clipped regions, the polygons of half-plane regions) are rounded
// to doubles, and only at vertices that are new intersection points.

#include <CGAL/Polygon_set_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "contact_sweep.hpp"
#include "halfplanes.hpp"
#include "messages.hpp"
#include "names.hpp"
#include "rings.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "value_checks.hpp"

namespace tlmp::abstraction {
namespace detail {
namespace {

using EPolygonSet = CGAL::Polygon_set_2<Epeck>;

/// How a region's part in the free space was found.
enum class ClipKind : std::uint8_t {
  Boolean,     ///< by CGAL's Boolean intersection
  Empty,       ///< no part (the region lies outside the boundary or inside a hole)
  Everything,  ///< the region contains the whole free space
  Part,        ///< the region minus some holes that lie inside it (no boundary meets another)
};

class WorkspaceBuilder {
 public:
  WorkspaceBuilder(Workspace input, std::string_view source) : w_(std::move(input)), report_(source) {}
  Workspace build();

 private:
  static bool drop_closing_vertex(Polygon& polygon);
  IRing checked_vertices(const std::string& path, Polygon& polygon) const;
  void check_simple(const std::string& path, const IRing& ring) const;
  static void orient_counter_clockwise(IRing& ring, Polygon& polygon);
  void check_boundary_and_holes();
  ERing halfplane_ring(std::size_t r);
  void check_region_geometry();
  void check_initial_values() const;
  bool hole_wholly_outside(std::size_t h) const;
  void compute_plain_free_space();
  void compute_free_space_by_boolean_ops();
  void clip_to_plain_free_space(EPolygonSet& set, const CGAL::Bbox_2& box) const;
  const Shape& free_shape();
  template <class Ring>
  std::optional<ClipKind> clip_plainly(const Ring& region, std::vector<std::size_t>& holes_inside) const;
  void clip_region(std::size_t r);
  void check_initial_in_free_space() const;
  ERing exact_region_ring(std::size_t r) const;
  const Shape& exact_clipped(std::size_t r);
  bool regions_overlap(std::size_t i, std::size_t j);
  void find_overlaps();

  Workspace w_;
  Reporter report_;
  IRing boundary_;
  std::vector<IRing> holes_;
  std::vector<CGAL::Bbox_2> hole_boxes_;
  /// When the boundary and hole rings meet nowhere: the ring enclosing each (0: the boundary,
  /// 1 + h: hole h).
  std::optional<std::vector<std::optional<std::uint32_t>>> nesting_;
  /// Without Boolean operations: the holes that bound the free space (inside the boundary and
  /// in no other hole).
  std::optional<std::vector<std::size_t>> plain_holes_;
  std::optional<Shape> free_shape_;
  /// The free space as CGAL computed it, when it took Boolean operations.
  std::optional<EPolygonSet> free_set_;
  /// Polygon regions as input rings (empty for half-plane regions), half-plane regions as
  /// exact rings (empty for polygon regions).
  std::vector<IRing> region_input_;
  std::vector<ERing> region_exact_;
  std::vector<ClipKind> clip_kind_;
  std::vector<std::vector<std::size_t>> holes_inside_;
  std::vector<std::optional<Shape>> clipped_exact_;
};

bool WorkspaceBuilder::drop_closing_vertex(Polygon& polygon) {
  // Rings close implicitly; GeoJSON and shapely write them closed, repeating the first vertex
  // at the end. Only that one exact repeat is dropped: whatever remains is checked as given.
  if (polygon.size() < 2 || polygon.back() != polygon.front()) return false;
  polygon.pop_back();
  return true;
}

IRing WorkspaceBuilder::checked_vertices(const std::string& path, Polygon& polygon) const {
  const bool closed = drop_closing_vertex(polygon);
  const std::size_t n = polygon.size();
  if (n < 3)
    report_.fail(path, "a polygon needs at least 3 vertices, got " + std::to_string(n) +
                           (closed ? " (besides the last, which repeats the first)" : ""));
  for (std::size_t i = 0; i < n; ++i)
    if (!within_range(polygon[i])) check_point(report_, element_path(path, i), polygon[i]);
  for (std::size_t i = 1; i < n; ++i)
    if (polygon[i] == polygon[i - 1]) report_.fail(element_path(path, i), "repeated consecutive vertex");
  if (polygon[n - 1] == polygon[0])
    report_.fail(element_path(path, n - 1),
                 "repeated consecutive vertex (the last vertex equals the first; polygons close implicitly)");
  IRing ring = to_input_ring(polygon);
  if (all_collinear(ring)) report_.fail(path, "zero area (all vertices are collinear)");
  return ring;
}

void WorkspaceBuilder::check_simple(const std::string& path, const IRing& ring) const {
  if (const auto contact = find_self_contact(ring))
    report_.fail(path, "self-intersecting polygon: " + describe_self_contact(ring, *contact));
}

void WorkspaceBuilder::orient_counter_clockwise(IRing& ring, Polygon& polygon) {
  if (ring_orientation(ring) != CGAL::CLOCKWISE) return;
  std::reverse(ring.begin(), ring.end());
  std::reverse(polygon.begin(), polygon.end());
}

void WorkspaceBuilder::check_boundary_and_holes() {
  boundary_ = checked_vertices("boundary", w_.boundary);
  for (std::size_t h = 0; h < w_.holes.size(); ++h) holes_.push_back(checked_vertices(element_path("holes", h), w_.holes[h]));
  // One sweep over all rings settles the usual case (every ring simple and apart from the
  // others) and tells how they nest; only when rings meet somewhere is each polygon checked on
  // its own, so that the first bad one in the file is named.
  ContactSweep<XY> sweep;
  auto ccw = [](const IRing& ring) { return ring_orientation(ring) == CGAL::COUNTERCLOCKWISE; };
  sweep.add_ring(boundary_, 0, ccw(boundary_));
  for (std::size_t h = 0; h < holes_.size(); ++h) sweep.add_ring(holes_[h], static_cast<std::uint32_t>(h + 1), ccw(holes_[h]));
  if (!sweep.run()) {
    nesting_ = sweep.enclosing();
  } else {
    check_simple("boundary", boundary_);
    for (std::size_t h = 0; h < holes_.size(); ++h) check_simple(element_path("holes", h), holes_[h]);
  }
  orient_counter_clockwise(boundary_, w_.boundary);
  for (std::size_t h = 0; h < holes_.size(); ++h) {
    orient_counter_clockwise(holes_[h], w_.holes[h]);
    hole_boxes_.push_back(ring_bbox(holes_[h]));
  }
}

ERing WorkspaceBuilder::halfplane_ring(std::size_t r) {
  Region& region = w_.regions[r];
  const std::string path = region_path(r) + ".halfplanes";
  for (std::size_t k = 0; k < region.halfplanes.size(); ++k) {
    const HalfPlane& h = region.halfplanes[k];
    if (!std::isfinite(h.a.x()) || !std::isfinite(h.a.y()) || !std::isfinite(h.b))
      report_.fail(element_path(path, k), "coefficient is not a finite number");
    if (h.a.x() == 0 && h.a.y() == 0) report_.fail(element_path(path, k), "the normal (a1, a2) is zero");
  }
  // The region is the half-planes' intersection within the boundary's bounding box, where it
  // matters (docs/worlds.md).
  ConvexPiece piece = box_piece(ring_bbox(boundary_));
  for (const HalfPlane& h : region.halfplanes) {
    piece = clip(piece, halfplane_line(h));
    if (piece.vertices.size() < 3) break;
  }
  if (piece.vertices.size() < 3 || all_collinear(piece.vertices))
    report_.fail(path, "empty region: the half-planes have no common interior inside the boundary's bounding box");
  if (const auto d = unbounded_direction(region.halfplanes))
    report_.fail(path, "unbounded region: the half-planes do not bound it in direction " + point_text(*d));
  region.polygon = to_polygon(piece.vertices);
  return std::move(piece.vertices);
}

void WorkspaceBuilder::check_region_geometry() {
  for (std::size_t r = 0; r < w_.regions.size(); ++r) {
    Region& region = w_.regions[r];
    if (!region.halfplanes.empty()) {
      region_input_.emplace_back();
      region_exact_.push_back(halfplane_ring(r));
      continue;
    }
    const std::string path = region_path(r) + ".polygon";
    IRing ring = checked_vertices(path, region.polygon);
    check_simple(path, ring);
    orient_counter_clockwise(ring, region.polygon);
    region_input_.push_back(std::move(ring));
    region_exact_.emplace_back();
  }
}

void WorkspaceBuilder::check_initial_values() const {
  if (w_.initial) check_point(report_, "initial", *w_.initial);
}

bool WorkspaceBuilder::hole_wholly_outside(std::size_t h) const {
  const IRing& hole = holes_[h];
  if (!CGAL::do_overlap(hole_boxes_[h], ring_bbox(boundary_))) return true;
  // Cheap certificates first; the Boolean intersection only for holes that cross the boundary
  // with no vertex strictly inside it.
  if (std::any_of(hole.begin(), hole.end(), [&](const IPoint& p) { return strictly_inside(boundary_, p); }))
    return false;
  if (std::any_of(boundary_.begin(), boundary_.end(), [&](const IPoint& p) { return strictly_inside(hole, p); }))
    return false;
  EPolygonSet common(to_exact_polygon(boundary_));
  common.intersection(to_exact_polygon(hole));
  return common.is_empty();
}

void WorkspaceBuilder::compute_plain_free_space() {
  const auto& enclosing = *nesting_;
  auto inside_boundary = [&](std::uint32_t ring) {
    for (auto e = enclosing[ring]; e; e = enclosing[*e])
      if (*e == 0) return true;
    return false;
  };
  auto encloses_boundary = [&](std::uint32_t ring) {
    for (auto e = enclosing[0]; e; e = enclosing[*e])
      if (*e == ring) return true;
    return false;
  };
  for (std::uint32_t h = 0; h < holes_.size(); ++h)
    if (!inside_boundary(h + 1) && !encloses_boundary(h + 1))
      report_.fail(element_path("holes", h), "the hole lies wholly outside the boundary");
  if (enclosing[0]) report_.fail("holes", "the holes cover the whole boundary: the free space is empty");
  PolygonWithHoles piece{w_.boundary, {}};
  plain_holes_.emplace();
  for (std::uint32_t h = 0; h < holes_.size(); ++h) {
    if (enclosing[h + 1] != std::optional<std::uint32_t>(0)) continue;  // inside another hole
    piece.holes.push_back(reversed(w_.holes[h]));
    plain_holes_->push_back(h);
  }
  w_.free_space = {std::move(piece)};
}

void WorkspaceBuilder::compute_free_space_by_boolean_ops() {
  for (std::size_t h = 0; h < holes_.size(); ++h)
    if (hole_wholly_outside(h)) report_.fail(element_path("holes", h), "the hole lies wholly outside the boundary");
  std::vector<EPolygon> holes;
  for (const IRing& hole : holes_) holes.push_back(to_exact_polygon(hole));
  EPolygonSet covered;
  covered.join(holes.begin(), holes.end());
  EPolygonSet free(to_exact_polygon(boundary_));
  free.difference(covered);
  if (free.is_empty()) report_.fail("holes", "the holes cover the whole boundary: the free space is empty");
  Shape shape;
  free.polygons_with_holes(std::back_inserter(shape));
  w_.free_space = to_output(shape);
  free_shape_ = std::move(shape);
  free_set_ = std::move(free);
}

void WorkspaceBuilder::clip_to_plain_free_space(EPolygonSet& set, const CGAL::Bbox_2& box) const {
  // Only the holes near the set can cut it: a polygon set of the whole free space would cost
  // time in the number of all holes for every region.
  set.intersection(to_exact_polygon(boundary_));
  std::vector<EPolygon> near;
  for (const std::size_t h : *plain_holes_)
    if (CGAL::do_overlap(hole_boxes_[h], box)) near.push_back(to_exact_polygon(holes_[h]));
  if (near.empty()) return;
  EPolygonSet cut;
  cut.join(near.begin(), near.end());
  set.difference(cut);
}

const Shape& WorkspaceBuilder::free_shape() {
  // Without Boolean operations the stored doubles are the input's, hence exact.
  if (!free_shape_) free_shape_ = to_exact_shape(w_.free_space);
  return *free_shape_;
}

template <class Ring>
std::optional<ClipKind> WorkspaceBuilder::clip_plainly(const Ring& region, std::vector<std::size_t>& holes_inside) const {
  using P = typename Ring::value_type;
  const CGAL::Bbox_2 box = ring_bbox(region);
  ContactSweep<SweepPoint<P>> sweep;
  sweep.add_ring(region, 0);
  sweep.add_ring(boundary_, 1, true, &box);
  std::uint32_t ring = 2;
  for (const std::size_t h : *plain_holes_)
    if (CGAL::do_overlap(hole_boxes_[h], box)) sweep.add_ring(holes_[h], ring++, true, &box);
  if (sweep.run()) return std::nullopt;
  // No boundary meets another: the region lies wholly inside or outside each ring, which one
  // vertex of it tells.
  const P& corner = region.front();
  if (!strictly_inside_input(boundary_, corner))
    return strictly_inside(region, convert_point<P>(boundary_.front())) ? ClipKind::Everything : ClipKind::Empty;
  for (const std::size_t h : *plain_holes_) {
    if (!CGAL::do_overlap(hole_boxes_[h], box)) continue;
    if (strictly_inside_input(holes_[h], corner)) return ClipKind::Empty;
    if (strictly_inside(region, convert_point<P>(holes_[h].front()))) holes_inside.push_back(h);
  }
  return ClipKind::Part;
}

void WorkspaceBuilder::clip_region(std::size_t r) {
  Region& region = w_.regions[r];
  const bool exact = !region_exact_[r].empty();
  std::vector<std::size_t> holes_inside;
  std::optional<ClipKind> kind;
  if (plain_holes_)
    kind = exact ? clip_plainly(region_exact_[r], holes_inside) : clip_plainly(region_input_[r], holes_inside);
  if (!kind) kind = ClipKind::Boolean;
  std::optional<Shape> shape;
  switch (*kind) {
    case ClipKind::Boolean: {
      EPolygonSet set(exact ? to_exact_polygon(region_exact_[r]) : to_exact_polygon(region_input_[r]));
      if (plain_holes_)
        clip_to_plain_free_space(set, exact ? ring_bbox(region_exact_[r]) : ring_bbox(region_input_[r]));
      else
        set.intersection(*free_set_);
      shape.emplace();
      set.polygons_with_holes(std::back_inserter(*shape));
      if (shape->empty()) kind = ClipKind::Empty;
      region.in_free_space = to_output(*shape);
      break;
    }
    case ClipKind::Everything: region.in_free_space = w_.free_space; break;
    case ClipKind::Part: {
      PolygonWithHoles piece{region.polygon, {}};
      for (const std::size_t h : holes_inside) piece.holes.push_back(reversed(w_.holes[h]));
      region.in_free_space = {std::move(piece)};
      break;
    }
    case ClipKind::Empty: break;
  }
  if (*kind == ClipKind::Empty) report_.fail(region_path(r), "no part of the region lies in the free space");
  clip_kind_.push_back(*kind);
  holes_inside_.push_back(std::move(holes_inside));
  clipped_exact_.push_back(std::move(shape));
}

void WorkspaceBuilder::check_initial_in_free_space() const {
  if (w_.initial && !free_space_contains(w_, *w_.initial))
    report_.fail("initial", "the point " + point_text(*w_.initial) + " is not in the free space");
}

ERing WorkspaceBuilder::exact_region_ring(std::size_t r) const {
  return region_exact_[r].empty() ? to_exact_ring(region_input_[r]) : region_exact_[r];
}

const Shape& WorkspaceBuilder::exact_clipped(std::size_t r) {
  if (clip_kind_[r] == ClipKind::Everything) return free_shape();
  if (!clipped_exact_[r]) {
    // ClipKind::Part: the region's exact ring with the holes inside it.
    EPolygonWithHoles piece(to_exact_polygon(exact_region_ring(r)));
    for (const std::size_t h : holes_inside_[r]) piece.add_hole(to_exact_polygon(holes_[h], true));
    clipped_exact_[r] = Shape{std::move(piece)};
  }
  return *clipped_exact_[r];
}

bool WorkspaceBuilder::regions_overlap(std::size_t i, std::size_t j) {
  const std::optional<bool> apart = !region_input_[i].empty() && !region_input_[j].empty()
                                        ? overlap_if_apart(region_input_[i], region_input_[j])
                                        : overlap_if_apart(exact_region_ring(i), exact_region_ring(j));
  // Boundaries apart: the interiors overlap only if one polygon lies inside the other, and
  // then so do their parts in the free space (each is non-empty).
  if (apart) return *apart;
  EPolygonSet common;
  common.join(exact_clipped(i).begin(), exact_clipped(i).end());
  EPolygonSet other;
  other.join(exact_clipped(j).begin(), exact_clipped(j).end());
  common.intersection(other);  // regularised: touching along edges or at points is empty
  return !common.is_empty();
}

void WorkspaceBuilder::find_overlaps() {
  // Candidate pairs by a sweep over bounding boxes; most pairs of a world are far apart.
  std::vector<std::pair<CGAL::Bbox_2, std::size_t>> boxes;
  for (std::size_t r = 0; r < w_.regions.size(); ++r)
    boxes.emplace_back(region_exact_[r].empty() ? ring_bbox(region_input_[r]) : ring_bbox(region_exact_[r]), r);
  std::sort(boxes.begin(), boxes.end(), [](const auto& a, const auto& b) { return a.first.xmin() < b.first.xmin(); });
  w_.disjoint_regions = true;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    for (std::size_t l = k + 1; l < boxes.size() && boxes[l].first.xmin() <= boxes[k].first.xmax(); ++l) {
      if (!CGAL::do_overlap(boxes[k].first, boxes[l].first)) continue;
      if (regions_overlap(boxes[k].second, boxes[l].second)) {
        w_.disjoint_regions = false;
        return;
      }
    }
  }
}

Workspace WorkspaceBuilder::build() {
  // Local checks first, in the order of the file, then those that need the free space.
  check_boundary_and_holes();
  check_region_names(w_.regions, report_);
  check_region_geometry();
  check_initial_values();
  check_mesh_values(report_, w_.mesh);
  if (nesting_)
    compute_plain_free_space();
  else
    compute_free_space_by_boolean_ops();
  for (std::size_t r = 0; r < w_.regions.size(); ++r) clip_region(r);
  check_initial_in_free_space();
  check_mesh_size(report_, w_);
  find_overlaps();
  return std::move(w_);
}

}  // namespace
}  // namespace detail

Workspace make_workspace(Workspace input, std::string_view source) {
  return detail::WorkspaceBuilder(std::move(input), source).build();
}

}  // namespace tlmp::abstraction
