// Closed-set membership on the stored doubles of a Workspace (free space, regions) and the area
// of the free space. Exact: the filtered predicates of the inexact-constructions kernel decide
// orientations of input doubles exactly.

#include <algorithm>
#include <cmath>
#include <vector>

#include "tlmp/abstraction/cgal_kernel.hpp"
#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::abstraction {
namespace {

using cgal::ILine;
using cgal::IPoint;

IPoint query_point(const Point& p) { return IPoint(p.x(), p.y()); }

bool on_segment(const Point& a, const Point& b, const Point& x) {
  return std::min(a.x(), b.x()) <= x.x() && x.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= x.y() &&
         x.y() <= std::max(a.y(), b.y()) && CGAL::collinear(query_point(a), query_point(b), query_point(x));
}

/// Exact point location in a ring by the crossing number of a rightward ray (half-open rule on
/// y, so vertices on the ray count once), with boundary points detected first.
CGAL::Bounded_side locate_in_ring(const Polygon& ring, const Point& x) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = ring[i];
    const Point& b = ring[(i + 1) % n];
    if (on_segment(a, b, x)) return CGAL::ON_BOUNDARY;
    if ((a.y() > x.y()) != (b.y() > x.y())) {
      const Point& low = a.y() < b.y() ? a : b;
      const Point& high = a.y() < b.y() ? b : a;
      if (CGAL::orientation(query_point(low), query_point(high), query_point(x)) == CGAL::LEFT_TURN) inside = !inside;
    }
  }
  return inside ? CGAL::ON_BOUNDED_SIDE : CGAL::ON_UNBOUNDED_SIDE;
}

bool piece_contains(const PolygonWithHoles& piece, const Point& x) {
  if (locate_in_ring(piece.outer, x) == CGAL::ON_UNBOUNDED_SIDE) return false;
  return std::none_of(piece.holes.begin(), piece.holes.end(),
                      [&](const Polygon& hole) { return locate_in_ring(hole, x) == CGAL::ON_BOUNDED_SIDE; });
}

bool halfplanes_contain(const std::vector<HalfPlane>& halfplanes, const Point& x) {
  return std::all_of(halfplanes.begin(), halfplanes.end(), [&](const HalfPlane& h) {
    return ILine(h.a.x(), h.a.y(), h.b).oriented_side(query_point(x)) != CGAL::ON_POSITIVE_SIDE;
  });
}

/// Twice the signed area (counter-clockwise positive), relative to the first vertex for
/// accuracy far from the origin.
double twice_signed_area(const Polygon& ring) {
  double sum = 0;
  const double x0 = ring[0].x();
  const double y0 = ring[0].y();
  for (std::size_t i = 1; i + 1 < ring.size(); ++i)
    sum += (ring[i].x() - x0) * (ring[i + 1].y() - y0) - (ring[i].y() - y0) * (ring[i + 1].x() - x0);
  return sum;
}

}  // namespace

double free_space_area(const Workspace& w) {
  double twice = 0;
  for (const PolygonWithHoles& piece : w.free_space) {
    twice += std::abs(twice_signed_area(piece.outer));
    for (const Polygon& hole : piece.holes) twice -= std::abs(twice_signed_area(hole));
  }
  return twice / 2;
}

bool free_space_contains(const Workspace& w, const Point& x) {
  return std::any_of(w.free_space.begin(), w.free_space.end(),
                     [&](const PolygonWithHoles& piece) { return piece_contains(piece, x); });
}

bool region_contains(const Workspace& w, std::size_t region, const Point& x) {
  const Region& r = w.regions.at(region);
  const bool in_region =
      r.halfplanes.empty() ? locate_in_ring(r.polygon, x) != CGAL::ON_UNBOUNDED_SIDE : halfplanes_contain(r.halfplanes, x);
  return in_region && free_space_contains(w, x);
}

}  // namespace tlmp::abstraction
