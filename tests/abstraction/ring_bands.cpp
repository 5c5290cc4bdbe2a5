// RingBands (the crossing-number test with the edges in horizontal bands) against its oracle,
// ring_contains' scan of every edge: random rings (convex, star-shaped with many vertices,
// self-crossing, with horizontal edges and repeated ordinates, combs of tall teeth) and queries
// at vertices' ordinates, on edges, anywhere and outside; the index's size stays linear.
#include "tlmp/abstraction/ring_bands.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "support/property.hpp"

using tlmp::abstraction::Point;
using tlmp::abstraction::Polygon;
using tlmp::abstraction::ring_contains;
using tlmp::abstraction::RingBands;
using tlmp::test::check_property;
using tlmp::test::uniform;

namespace {

/// Coordinates on a coarse lattice now and then, so that ordinates repeat and edges are
/// horizontal; otherwise anywhere.
double coordinate(double extent, bool lattice) {
  return lattice ? std::round(uniform(-extent, extent)) : uniform(-extent, extent);
}

Polygon random_ring() {
  const int shape = *rc::gen::inRange(0, 4);
  const auto n = static_cast<std::size_t>(*rc::gen::resize(100, rc::gen::inRange(3, 400)));
  const double extent = uniform(1, 50);
  const bool lattice = *rc::gen::arbitrary<bool>();
  Polygon ring;
  if (shape == 0) {  // star-shaped: radii at increasing angles
    for (std::size_t i = 0; i < n; ++i) {
      const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
      const double r = extent * uniform(0.2, 1);
      ring.emplace_back(r * std::cos(t), r * std::sin(t));
    }
  } else if (shape == 1) {  // a comb: tall teeth, so that the bands must be coarsened
    const std::size_t teeth = n / 4 + 1;
    for (std::size_t i = 0; i < teeth; ++i) {
      const double x = 4.0 * static_cast<double>(i);
      ring.emplace_back(x, 0);
      ring.emplace_back(x, extent);
      ring.emplace_back(x + 2, extent);
      ring.emplace_back(x + 2, 0);
    }
    ring.emplace_back(4.0 * static_cast<double>(teeth), -1);
    ring.emplace_back(0, -1);
  } else {  // any points: self-crossing rings
    for (std::size_t i = 0; i < n; ++i) ring.emplace_back(coordinate(extent, lattice), coordinate(extent, lattice));
  }
  return ring;
}

Point random_query(const Polygon& ring) {
  const int kind = *rc::gen::inRange(0, 4);
  const Point& a = ring[static_cast<std::size_t>(*rc::gen::inRange<std::size_t>(0, ring.size()))];
  const Point& b = ring[static_cast<std::size_t>(*rc::gen::inRange<std::size_t>(0, ring.size()))];
  switch (kind) {
    case 0: return {uniform(-60, 60), a.y()};  // at a vertex's ordinate
    case 1: return a + uniform(0, 1) * (b - a);  // on a chord (on an edge when adjacent)
    case 2: return a;  // a vertex
    default: return {uniform(-200, 200), uniform(-200, 200)};  // anywhere, often outside
  }
}

}  // namespace

TEST_CASE("RingBands answers as ring_contains' scan of every edge") {
  int inside = 0;
  int outside = 0;
  check_property("bands = scan on random rings and queries", 300, [&] {
    const Polygon ring = random_ring();
    const RingBands bands(ring);
    RC_ASSERT(bands.bands() >= 1u);
    RC_ASSERT(bands.bands() <= ring.size());
    // Each edge meets at most |Δy| · bands / height + 2 bands, and the bands are chosen so
    // that the first terms sum to at most 15 per edge.
    RC_ASSERT(bands.entries() <= 17 * ring.size());
    for (int i = 0; i < 50; ++i) {
      const Point x = random_query(ring);
      const bool expected = ring_contains(ring, x);
      RC_ASSERT(bands.contains(x) == expected);
      ++(expected ? inside : outside);
    }
  });
  // Both answers were exercised.
  CHECK(inside > 1000);
  CHECK(outside > 1000);
}

TEST_CASE("RingBands: many bands for a many-sided ring, few for a comb of tall teeth") {
  Polygon circle;
  for (int i = 0; i < 10000; ++i) {
    const double t = 2 * std::numbers::pi * i / 10000;
    circle.emplace_back(std::cos(t), std::sin(t));
  }
  const RingBands round(circle);
  CHECK(round.bands() > 2000u);
  CHECK(round.entries() <= 3 * circle.size());
  CHECK(round.contains({0, 0}));
  CHECK_FALSE(round.contains({1.5, 0}));

  Polygon comb;
  for (int i = 0; i < 2500; ++i) {
    comb.emplace_back(4 * i, 0);
    comb.emplace_back(4 * i, 100);
    comb.emplace_back(4 * i + 2, 100);
    comb.emplace_back(4 * i + 2, 0);
  }
  comb.emplace_back(10000, -1);
  comb.emplace_back(0, -1);
  const RingBands teeth(comb);
  CHECK(teeth.bands() <= 31u);  // 15 · 10,002 edges · height 101 / Σ|Δy| 500,002
  CHECK(teeth.entries() <= 17 * comb.size());
  CHECK(teeth.contains({1, 50}));
  CHECK_FALSE(teeth.contains({3, 50}));
}

TEST_CASE("RingBands: edge cases and bad rings") {
  const Polygon square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const RingBands bands(square);
  // The scan's half-open convention: the bottom edge's ordinate counts, the top's does not.
  for (const Point& x : {Point(0.5, 0.5), Point(0.5, 0), Point(0.5, 1), Point(0, 0.5), Point(1, 0.5),
                         Point(-1, 0.5), Point(0.5, -1), Point(0.5, 2)}) {
    CHECK(bands.contains(x) == ring_contains(square, x));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(bands.contains({nan, 0.5}));
  CHECK_FALSE(bands.contains({0.5, nan}));
  CHECK_FALSE(bands.contains({0.5, std::numeric_limits<double>::infinity()}));
  // A flat ring: every edge horizontal, nothing inside.
  const RingBands flat(Polygon{{0, 0}, {1, 0}, {2, 0}});
  CHECK_FALSE(flat.contains({0.5, 0}));
  CHECK_THROWS_AS(RingBands(Polygon{{0, 0}, {1, 1}}), std::invalid_argument);
  CHECK_THROWS_AS(RingBands(Polygon{{0, 0}, {1, nan}, {1, 1}}), std::invalid_argument);
}
