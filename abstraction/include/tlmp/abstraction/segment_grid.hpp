#pragma once
/// \file
/// "Is any of these segments within r of x" in O(1) expected for any number of segments: the
/// bucket grid behind the triangulation's lattice seeding (seeds closer than half a spacing
/// to a constraint are dropped) and its Boundary-or-Hole test of edges against the workspace's
/// boundary ring (docs/abstraction.md).

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::abstraction {

/// A segment from [0] to [1]: the workspace's ConstraintSegment (one type for both).
using Segment = ConstraintSegment;

/// Euclidean distance from x to the segment ab (to a when a == b).
double distance_to_segment(const Point& x, const Point& a, const Point& b);

/// The segments are sampled every half of the smaller cell side and each sample's cell lists
/// its segment, so a segment within r of x has a sample in a window of cells around x's cell,
/// whose half-widths follow from r, the sampling step and the cell sides. (Sampling rather than
/// covering each segment's box: a long diagonal constraint would cover (L / cell)² cells.) The
/// distance test itself is exact (distance_to_segment), so the bucketing only decides which
/// segments are tried, never the answer: `near` is "some segment has distance < r" (Open) or
/// "≤ r" (Closed), as a scan of all segments would say. The cell sides are the caller's: the
/// lattice seeding wants cells of its clearance, the boundary test (whose tolerance is 10^-9 of
/// the world) about one cell per edge.
class SegmentGrid {
 public:
  /// Whether a distance of exactly r counts as near.
  enum class Bound { Open, Closed };

  /// radius ≥ 0 and cell sides > 0 (finite).
  SegmentGrid(std::vector<Segment> segments, double radius, Bound bound, const Point& cell);

  bool near(const Point& x) const;

 private:
  std::pair<std::size_t, std::size_t> cell_of(const Point& p) const;

  std::vector<Segment> segments_;
  double radius_;
  Bound bound_;
  Point cell_;
  Point lo_ = Point::Zero(), hi_ = Point::Zero();
  std::size_t cols_ = 0, rows_ = 0;
  double reach_cols_ = 0, reach_rows_ = 0;  ///< the window's half-widths, in cells
  std::vector<std::vector<std::uint32_t>> cells_;
};

}  // namespace tlmp::abstraction
