#pragma once
// The exact rings of the world loader: input polygons as rings of the inexact-constructions
// kernel (whose filtered predicates are exact on input doubles), exact rings and planar sets of
// the exact-constructions kernel where new points arise, and the conversions between them and
// the Workspace's doubles. Included only by the loader's CGAL translation units.

#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <type_traits>
#include <vector>

#include "tlmp/abstraction/cgal_kernel.hpp"
#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::abstraction::detail {

using cgal::Epeck;
using cgal::Epick;
using cgal::ELine;
using cgal::EPoint;
using cgal::IPoint;

using EPolygon = CGAL::Polygon_2<Epeck>;
using EPolygonWithHoles = CGAL::Polygon_with_holes_2<Epeck>;
/// A closed vertex sequence (the last vertex connects to the first) with exact coordinates.
using ERing = std::vector<EPoint>;
/// An exact planar set: polygons with holes whose interiors are pairwise disjoint.
using Shape = std::vector<EPolygonWithHoles>;

// Input polygons work on doubles: the filtered predicates of the inexact-constructions kernel
// are exact on them and need no allocation per point.
using IRing = std::vector<IPoint>;

/// A ring of input vertices: the filtered predicates of the inexact-constructions kernel are
/// exact on them and about three times faster than the lazy exact kernel's.
inline IRing to_input_ring(const Polygon& polygon) {
  IRing ring;
  ring.reserve(polygon.size());
  for (const Point& p : polygon) ring.emplace_back(p.x(), p.y());
  return ring;
}

inline EPoint to_exact(const IPoint& p) { return EPoint(p.x(), p.y()); }
inline EPoint to_exact(const EPoint& p) { return p; }

template <class Ring>
ERing to_exact_ring(const Ring& ring) {
  ERing exact;
  exact.reserve(ring.size());
  for (const auto& p : ring) exact.push_back(to_exact(p));
  return exact;
}

template <class Ring>
EPolygon to_exact_polygon(const Ring& ring, bool reversed = false) {
  EPolygon polygon;
  for (const auto& p : ring) polygon.push_back(to_exact(p));
  if (reversed) polygon.reverse_orientation();
  return polygon;
}

inline Point to_point(const EPoint& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

/// Rounds to doubles; rounding may merge nearby intersection points, which are dropped again.
template <class Range>
Polygon to_polygon(const Range& vertices) {
  Polygon polygon;
  for (const EPoint& p : vertices) {
    const Point q = to_point(p);
    if (polygon.empty() || polygon.back() != q) polygon.push_back(q);
  }
  while (polygon.size() > 1 && polygon.front() == polygon.back()) polygon.pop_back();
  return polygon;
}

inline std::vector<PolygonWithHoles> to_output(const Shape& shape) {
  std::vector<PolygonWithHoles> out;
  for (const EPolygonWithHoles& piece : shape) {
    PolygonWithHoles p;
    p.outer = to_polygon(piece.outer_boundary());
    if (p.outer.size() < 3) continue;
    for (const EPolygon& hole : piece.holes()) {
      Polygon h = to_polygon(hole);
      if (h.size() >= 3) p.holes.push_back(std::move(h));
    }
    out.push_back(std::move(p));
  }
  return out;
}

/// The exact form of a set held in doubles that are exact (input vertices only).
inline Shape to_exact_shape(const std::vector<PolygonWithHoles>& pieces) {
  Shape shape;
  for (const PolygonWithHoles& piece : pieces) {
    EPolygonWithHoles exact(to_exact_polygon(to_input_ring(piece.outer)));
    for (const Polygon& hole : piece.holes) exact.add_hole(to_exact_polygon(to_input_ring(hole)));
    shape.push_back(std::move(exact));
  }
  return shape;
}

inline Polygon reversed(Polygon polygon) {
  std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

/// The orientation of a simple ring: the turn at its lexicographically smallest vertex, which
/// is always convex (O(n), exact).
template <class Ring>
CGAL::Orientation ring_orientation(const Ring& ring) {
  const auto smallest = std::min_element(ring.begin(), ring.end(), [](const auto& a, const auto& b) {
    return CGAL::compare_xy(a, b) == CGAL::SMALLER;
  });
  const std::size_t i = static_cast<std::size_t>(smallest - ring.begin());
  const std::size_t n = ring.size();
  return CGAL::orientation(ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
}

template <class Ring>
bool all_collinear(const Ring& ring) {
  // No two consecutive vertices are equal here, so ring[0] and ring[1] define the line.
  return std::all_of(ring.begin() + 2, ring.end(), [&](const auto& p) { return CGAL::collinear(ring[0], ring[1], p); });
}

template <class Ring>
CGAL::Bbox_2 ring_bbox(const Ring& ring) {
  CGAL::Bbox_2 box;
  for (const auto& p : ring) box += p.bbox();
  return box;
}

template <class Point2>
bool strictly_inside(const std::vector<Point2>& ring, const Point2& p) {
  using K = typename CGAL::Kernel_traits<Point2>::Kernel;
  return CGAL::bounded_side_2(ring.begin(), ring.end(), p, K()) == CGAL::ON_BOUNDED_SIDE;
}

/// A point of the input kernel as a point of kernel K.
template <class P>
P convert_point(const IPoint& p) {
  if constexpr (std::is_same_v<P, IPoint>)
    return p;
  else
    return EPoint(p.x(), p.y());
}

/// Whether p lies strictly inside an input ring, for a p of either kernel.
template <class P>
bool strictly_inside_input(const IRing& ring, const P& p) {
  if constexpr (std::is_same_v<P, IPoint>)
    return strictly_inside(ring, p);
  else
    return strictly_inside(to_exact_ring(ring), p);  // rare: a half-plane region
}

}  // namespace tlmp::abstraction::detail
