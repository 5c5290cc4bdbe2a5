// The constraints of the triangulation: the edges of the free space's rings and of the regions'
// polygons cut at every crossing, touching vertex and collinear overlap by CGAL's surface sweep
// with exact constructions (workspace.hpp, constraint_segments).

#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Surface_sweep_2_algorithms.h>

#include <algorithm>
#include <cstdint>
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

}  // namespace

std::vector<ConstraintSegment> constraint_segments(const Workspace& w) {
  const std::vector<ConstraintSegment> input = constraint_edges(w);
  // Each edge carries its index through the sweep; a piece where edges overlap carries all of
  // theirs.
  using Traits = CGAL::Arr_consolidated_curve_data_traits_2<CGAL::Arr_segment_traits_2<Epeck>, std::uint32_t>;
  std::vector<Traits::Curve_2> edges;
  std::vector<EPoint> edge_source;
  for (const auto& [a, b] : input) {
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
    const std::uint32_t edge = *std::min_element(piece.data().begin(), piece.data().end());
    const EPoint& origin = edge_source[edge];
    EPoint from = piece.source(), to = piece.target();
    if (CGAL::compare_distance_to_point(origin, to, from) == CGAL::SMALLER) std::swap(from, to);
    placed.push_back({edge, CGAL::squared_distance(origin, from), from, to});
  }
  std::sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) {
    return a.edge != b.edge ? a.edge < b.edge : a.distance < b.distance;
  });
  // Rounded from the exact value (not the lazy kernel's interval), so that every piece that
  // ends at a crossing gets the same double point, whichever pair of edges made it.
  auto rounded = [](const EPoint& p) {
    return Point(CGAL::to_double(CGAL::exact(p.x())), CGAL::to_double(CGAL::exact(p.y())));
  };
  std::vector<ConstraintSegment> segments;
  segments.reserve(placed.size());
  for (const Placed& p : placed) {
    const ConstraintSegment s{rounded(p.from), rounded(p.to)};
    if (s[0] != s[1]) segments.push_back(s);
  }
  return segments;
}

}  // namespace tlmp::abstraction
