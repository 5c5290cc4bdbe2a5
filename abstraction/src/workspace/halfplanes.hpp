#pragma once
// Half-plane regions (the paper's P_i = ∩_k {x : a_ik·x + b_ik ≤ 0}): exact clipping of a
// convex polygon by half-planes, and whether half-planes bound their intersection. Included
// only by the loader's CGAL translation unit (builder.cpp).

#include <CGAL/Bbox_2.h>

#include <algorithm>
#include <optional>
#include <vector>

#include "rings.hpp"

namespace tlmp::abstraction::detail {

/// A convex polygon with, for each vertex, the line supporting the edge leaving it, so that
/// clipping computes every new vertex as the intersection of two input lines (the exact
/// expressions stay shallow however many half-planes there are).
struct ConvexPiece {
  std::vector<EPoint> vertices;
  std::vector<ELine> edge_lines;
};

inline ConvexPiece box_piece(const CGAL::Bbox_2& box) {
  ConvexPiece piece;
  piece.vertices = {EPoint(box.xmin(), box.ymin()), EPoint(box.xmax(), box.ymin()),
                    EPoint(box.xmax(), box.ymax()), EPoint(box.xmin(), box.ymax())};
  for (std::size_t i = 0; i < 4; ++i) piece.edge_lines.emplace_back(piece.vertices[i], piece.vertices[(i + 1) % 4]);
  return piece;
}

inline EPoint line_intersection(const ELine& a, const ELine& b) {
  const auto meet = CGAL::intersection(a, b);
  return boost::get<EPoint>(*meet);  // callers only intersect lines that cross
}

/// Sutherland–Hodgman against one half-plane {x : line(x) ≤ 0}.
inline ConvexPiece clip(const ConvexPiece& piece, const ELine& line) {
  ConvexPiece out;
  const std::size_t n = piece.vertices.size();
  auto keep = [&](const EPoint& p, const ELine& l) {
    out.vertices.push_back(p);
    out.edge_lines.push_back(l);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const EPoint& p = piece.vertices[i];
    const EPoint& q = piece.vertices[(i + 1) % n];
    const CGAL::Oriented_side sp = line.oriented_side(p);
    const CGAL::Oriented_side sq = line.oriented_side(q);
    const ELine& edge = piece.edge_lines[i];
    if (sp == CGAL::ON_POSITIVE_SIDE) {
      if (sq == CGAL::ON_NEGATIVE_SIDE) keep(line_intersection(edge, line), edge);
    } else if (sq == CGAL::ON_POSITIVE_SIDE) {
      // Leaving: the kept part continues along the clipping line.
      if (sp == CGAL::ON_NEGATIVE_SIDE) {
        keep(p, edge);
        keep(line_intersection(edge, line), line);
      } else {
        keep(p, line);
      }
    } else {
      keep(p, edge);
    }
  }
  return out;
}

inline ELine halfplane_line(const HalfPlane& h) { return ELine(h.a.x(), h.a.y(), h.b); }

/// Whether the half-planes' normals leave some direction d with a·d ≤ 0 for all of them (then
/// a non-empty intersection is unbounded): they bound it iff every angular gap between
/// consecutive normals is below π. Returns such a direction.
inline std::optional<Point> unbounded_direction(const std::vector<HalfPlane>& halfplanes) {
  std::vector<Epeck::Direction_2> normals;
  for (const HalfPlane& h : halfplanes) normals.emplace_back(h.a.x(), h.a.y());
  std::sort(normals.begin(), normals.end());
  normals.erase(std::unique(normals.begin(), normals.end()), normals.end());
  const std::size_t n = normals.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Epeck::Vector_2 u = normals[i].vector();
    const Epeck::Vector_2 v = normals[(i + 1) % n].vector();
    if (n == 1 || CGAL::orientation(u, v) != CGAL::LEFT_TURN) {
      // The gap after u is at least π: the direction u turned by +90° makes a non-positive
      // product with every normal.
      const Point d(-CGAL::to_double(u.y()), CGAL::to_double(u.x()));
      return d / d.norm() + Point::Zero();  // + 0 turns -0 into 0 for the message
    }
  }
  return std::nullopt;
}

}  // namespace tlmp::abstraction::detail
