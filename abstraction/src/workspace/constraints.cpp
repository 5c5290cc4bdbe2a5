// The constraints of the triangulation: the edges of the free space's rings and of the regions'
// polygons cut at every crossing, touching vertex and collinear overlap by CGAL's surface sweep
// with exact constructions (workspace.hpp, constraint_segments).

#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Surface_sweep_2_algorithms.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <iterator>
#include <utility>
#include <vector>

#include "tlmp/abstraction/cgal_kernel.hpp"
#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::abstraction {
namespace {

using cgal::Epeck;
using cgal::EPoint;
using cgal::ESegment;
using cgal::IPoint;

/// The edges of constraint_segments, in their order.
std::vector<ConstraintSegment> constraint_edges(const Workspace& w) {
  std::vector<ConstraintSegment> edges;
  auto add_ring = [&](const Polygon& ring) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (ring[i] != ring[(i + 1) % ring.size()]) edges.push_back({ring[i], ring[(i + 1) % ring.size()]});
    }
  };
  for (const PolygonWithHoles& piece : w.free_space) {
    add_ring(piece.outer);
    for (const Polygon& hole : piece.holes) add_ring(hole);
  }
  for (const Region& r : w.regions) add_ring(r.polygon);
  return edges;
}

IPoint inexact(const Point& p) { return IPoint(p.x(), p.y()); }

/// Whether two edges that intersect meet only at one shared end (like consecutive edges of a
/// ring), which cuts neither: a common end, and the other ends not collinear with it on the same
/// side. Exact: collinearity and angle are filtered predicates on the input doubles.
bool meet_only_at_common_end(const ConstraintSegment& e, const ConstraintSegment& f) {
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      if (e[i] != f[j]) continue;
      if (e[1 - i] == f[1 - j]) return false;  // the same edge twice
      const IPoint p = inexact(e[i]), a = inexact(e[1 - i]), b = inexact(f[1 - j]);
      return !(CGAL::collinear(p, a, b) && CGAL::angle(a, p, b) == CGAL::ACUTE);
    }
  }
  return false;
}

/// Per edge, whether it meets another edge anywhere but at one shared end: only those can be
/// cut, and the pieces of each depend only on the edges it meets, which are flagged too. The
/// candidate pairs come from a uniform grid of the edges' bounding boxes (about one edge per
/// cell, an edge entered in every cell its box covers; the cell of a coordinate is monotone in
/// it, so boxes that overlap share a cell), each pair tested exactly.
std::vector<bool> edges_that_meet_others(const std::vector<ConstraintSegment>& edges) {
  std::vector<bool> meets(edges.size(), false);
  if (edges.size() < 2) return meets;
  Point lo = edges[0][0], hi = edges[0][0];
  for (const ConstraintSegment& e : edges) {
    for (const Point& p : e) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Point extent = hi - lo;
  double side = std::sqrt(extent.x() * extent.y() / static_cast<double>(edges.size()));
  if (!(side > 0) || !std::isfinite(side)) side = std::max({extent.x(), extent.y(), 1.0});
  constexpr double kMaxCells = 1 << 12;  // per axis
  const auto cells_along = [&](double length) {
    return static_cast<std::size_t>(std::min(kMaxCells, std::floor(length / side) + 1));
  };
  const std::size_t cols = cells_along(extent.x()), rows = cells_along(extent.y());
  const auto cell = [&](double v, double origin, std::size_t n) {
    const double c = std::floor((v - origin) / side);
    return c <= 0 ? std::size_t{0} : std::min(static_cast<std::size_t>(c), n - 1);
  };
  std::vector<std::vector<std::uint32_t>> grid(cols * rows);
  for (std::uint32_t k = 0; k < edges.size(); ++k) {
    const ConstraintSegment& e = edges[k];
    const std::size_t i0 = cell(std::min(e[0].x(), e[1].x()), lo.x(), cols);
    const std::size_t i1 = cell(std::max(e[0].x(), e[1].x()), lo.x(), cols);
    const std::size_t j0 = cell(std::min(e[0].y(), e[1].y()), lo.y(), rows);
    const std::size_t j1 = cell(std::max(e[0].y(), e[1].y()), lo.y(), rows);
    for (std::size_t j = j0; j <= j1; ++j) {
      for (std::size_t i = i0; i <= i1; ++i) grid[j * cols + i].push_back(k);
    }
  }
  for (const std::vector<std::uint32_t>& in_cell : grid) {
    for (std::size_t x = 0; x < in_cell.size(); ++x) {
      for (std::size_t y = x + 1; y < in_cell.size(); ++y) {
        const std::uint32_t a = in_cell[x], b = in_cell[y];
        if (meets[a] && meets[b]) continue;
        const ConstraintSegment& e = edges[a];
        const ConstraintSegment& f = edges[b];
        if (!CGAL::do_intersect(cgal::ISegment(inexact(e[0]), inexact(e[1])),
                                cgal::ISegment(inexact(f[0]), inexact(f[1]))) ||
            meet_only_at_common_end(e, f)) {
          continue;
        }
        meets[a] = true;
        meets[b] = true;
      }
    }
  }
  return meets;
}

}  // namespace

std::vector<ConstraintSegment> constraint_segments(const Workspace& w) {
  const std::vector<ConstraintSegment> input = constraint_edges(w);
  // An edge that meets no other but at a shared end is a piece of its own; only the others go
  // through the sweep, whose exact constructions are its cost. Each carries its rank among them
  // through the sweep (ranks are in the edges' order); a piece where edges overlap carries all
  // of theirs.
  const std::vector<bool> cut = edges_that_meet_others(input);
  std::vector<std::uint32_t> edge_of_rank;
  using Traits = CGAL::Arr_consolidated_curve_data_traits_2<CGAL::Arr_segment_traits_2<Epeck>, std::uint32_t>;
  std::vector<Traits::Curve_2> edges;
  std::vector<EPoint> edge_source;
  for (std::uint32_t k = 0; k < input.size(); ++k) {
    if (!cut[k]) continue;
    const auto& [a, b] = input[k];
    edge_of_rank.push_back(k);
    edge_source.emplace_back(a.x(), a.y());
    edges.emplace_back(ESegment(edge_source.back(), EPoint(b.x(), b.y())), static_cast<std::uint32_t>(edges.size()));
  }
  std::vector<Traits::X_monotone_curve_2> pieces;
  Traits traits;
  CGAL::compute_subcurves(edges.begin(), edges.end(), std::back_inserter(pieces), false, traits);

  // In the order of the edges, and along each edge from its first vertex: the order in which
  // inserting the rings one by one would have met them, so that a world without crossings gets
  // the triangulation it always had.
  struct Placed {
    std::uint32_t edge;
    Epeck::FT distance;  // squared, from the edge's first vertex to the piece's near end
    EPoint from, to;
  };
  std::vector<Placed> placed;
  placed.reserve(pieces.size());
  for (const auto& piece : pieces) {
    const std::uint32_t rank = *std::min_element(piece.data().begin(), piece.data().end());
    const EPoint& origin = edge_source[rank];
    EPoint from = piece.source(), to = piece.target();
    if (CGAL::compare_distance_to_point(origin, to, from) == CGAL::SMALLER) std::swap(from, to);
    placed.push_back({edge_of_rank[rank], CGAL::squared_distance(origin, from), from, to});
  }
  std::sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) {
    return a.edge != b.edge ? a.edge < b.edge : a.distance < b.distance;
  });
  // Rounded from the exact value (not the lazy kernel's interval), so that every piece that
  // ends at a crossing gets the same double point, whichever pair of edges made it.
  auto rounded = [](const EPoint& p) {
    return Point(CGAL::to_double(CGAL::exact(p.x())), CGAL::to_double(CGAL::exact(p.y())));
  };
  // The uncut edges, whole (their ends are input doubles: rounding the exact value would give
  // them back), merged in at their places.
  std::vector<ConstraintSegment> segments;
  segments.reserve(input.size() + placed.size());
  std::size_t next = 0;
  for (std::uint32_t k = 0; k < input.size(); ++k) {
    if (!cut[k]) {
      segments.push_back(input[k]);
      continue;
    }
    for (; next < placed.size() && placed[next].edge == k; ++next) {
      const ConstraintSegment s{rounded(placed[next].from), rounded(placed[next].to)};
      if (s[0] != s[1]) segments.push_back(s);
    }
  }
  return segments;
}

}  // namespace tlmp::abstraction
