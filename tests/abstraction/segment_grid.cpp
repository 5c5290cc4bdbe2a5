// SegmentGrid ("is any segment within r of x") against its oracle, a scan of every segment
// with the same exact distance: random segments (points, short and long diagonal ones), radii,
// cell sides from far below to far above the radius and unequal per axis, and queries on the
// segments, at about the radius from them and anywhere; plus bad arguments.
#include "tlmp/abstraction/segment_grid.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

#include "support/property.hpp"

using tlmp::abstraction::distance_to_segment;
using tlmp::abstraction::Point;
using tlmp::abstraction::Segment;
using tlmp::abstraction::SegmentGrid;
using tlmp::test::check_property;
using tlmp::test::uniform;

namespace {

bool scan_near(const std::vector<Segment>& segments, const Point& x, double r, SegmentGrid::Bound bound) {
  for (const Segment& s : segments) {
    const double d = distance_to_segment(x, s[0], s[1]);
    if (bound == SegmentGrid::Bound::Open ? d < r : d <= r) return true;
  }
  return false;
}

Point random_point(double extent) { return {uniform(-extent, extent), uniform(-extent, extent)}; }

}  // namespace

TEST_CASE("SegmentGrid answers as a scan of all segments") {
  int near_answers = 0;
  int far_answers = 0;
  check_property("grid = scan on random segments, radii, cells and queries", 300, [&] {
    const double extent = uniform(1, 100);
    std::vector<Segment> segments;
    const auto count = *rc::gen::resize(100, rc::gen::inRange(1, 30));
    for (int i = 0; i < count; ++i) {
      const Point a = random_point(extent);
      // A point, a short segment or one across the box.
      const int shape = *rc::gen::inRange(0, 3);
      const Point b = shape == 0 ? a : shape == 1 ? a + random_point(extent / 50) : random_point(extent);
      segments.push_back({a, b});
    }
    const double radius = extent * uniform(0, 0.1);
    const Point cell{std::max(radius, extent * 1e-3) * uniform(0.2, 8),
                     std::max(radius, extent * 1e-3) * uniform(0.2, 8)};
    const auto bound = *rc::gen::inRange(0, 2) == 0 ? SegmentGrid::Bound::Open : SegmentGrid::Bound::Closed;
    const SegmentGrid grid(segments, radius, bound, cell);
    for (int k = 0; k < 40; ++k) {
      const Segment& s = segments[static_cast<std::size_t>(*rc::gen::inRange(0, count))];
      const Point on = s[0] + (s[1] - s[0]) * uniform(0, 1);
      const double angle = uniform(0, 6.283185307179586);
      // On a segment, about the radius away from one (inside and outside), or anywhere.
      const Point x = k % 3 == 0   ? on
                      : k % 3 == 1 ? on + radius * uniform(0.9, 1.1) * Point{std::cos(angle), std::sin(angle)}
                                   : random_point(1.5 * extent);
      const bool expected = scan_near(segments, x, radius, bound);
      RC_ASSERT(grid.near(x) == expected);
      ++(expected ? near_answers : far_answers);
    }
  });
  CHECK(near_answers > 1000);
  CHECK(far_answers > 1000);
}

TEST_CASE("SegmentGrid: the bound of exactly r, no segments, far points, bad arguments") {
  const std::vector<Segment> one = {Segment{Point{0, 0}, Point{10, 0}}};
  CHECK(SegmentGrid(one, 1, SegmentGrid::Bound::Closed, Point{1, 1}).near(Point{5, 1}));
  CHECK_FALSE(SegmentGrid(one, 1, SegmentGrid::Bound::Open, Point{1, 1}).near(Point{5, 1}));
  CHECK_FALSE(SegmentGrid({}, 1, SegmentGrid::Bound::Closed, Point{1, 1}).near(Point{0, 0}));
  const SegmentGrid grid(one, 1, SegmentGrid::Bound::Closed, Point{0.01, 0.01});
  CHECK_FALSE(grid.near(Point{1e300, -1e300}));
  CHECK_FALSE(grid.near(Point{std::numeric_limits<double>::quiet_NaN(), 0}));
  CHECK_THROWS_AS(SegmentGrid(one, -1, SegmentGrid::Bound::Open, Point{1, 1}), std::invalid_argument);
  CHECK_THROWS_AS(SegmentGrid(one, 1, SegmentGrid::Bound::Open, Point{0, 1}), std::invalid_argument);
}
