// The exact observation signal (verify/signal.hpp): hand-made paths with signals computed by hand
// (entering and leaving a region, a touch at a corner, a slide along an edge, two regions sharing
// an edge, jumps, a start on a boundary, a hole, breakpoints at non-dyadic times), the Entered
// convention, bad input; and a RapidCheck oracle: on random paths in worlds of random square
// regions, the signal agrees with region_contains / free_space_contains at every point of a grid
// of times fine enough to hold every breakpoint, so that breakpoints sit exactly where the
// membership changes.
#include "tlmp/verify/signal.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/property.hpp"

using namespace tlmp::verify;
using tlmp::abstraction::Point;
using tlmp::abstraction::Polygon;
using tlmp::abstraction::Region;
using tlmp::abstraction::Workspace;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// The 10 × 10 room with the given regions and holes.
Workspace room(const std::vector<std::pair<std::string, Polygon>>& regions, std::vector<Polygon> holes = {}) {
  Workspace w;
  w.boundary = rect(0, 0, 10, 10);
  w.holes = std::move(holes);
  for (const auto& [name, polygon] : regions) {
    Region r;
    r.name = name;
    r.polygon = polygon;
    w.regions.push_back(std::move(r));
  }
  return tlmp::abstraction::make_workspace(std::move(w), "test");
}

TimedPath path(std::vector<std::pair<double, Point>> points) {
  TimedPath p;
  for (const auto& [t, x] : points) p.points.push_back({t, x});
  return p;
}

struct Expected {
  bool instant;
  double begin;
  double end;
  std::vector<std::string> labels;
  bool in_free_space = true;
};

Expected at(double t, std::vector<std::string> labels, bool free = true) { return {true, t, t, std::move(labels), free}; }
Expected during(double a, double b, std::vector<std::string> labels, bool free = true) {
  return {false, a, b, std::move(labels), free};
}

std::string describe(const ObservationSignal& s) {
  std::ostringstream out;
  for (std::size_t i = 0; i < s.pieces.size(); ++i) {
    const SignalPiece& p = s.pieces[i];
    if (p.instant)
      out << "{" << p.begin << "}";
    else
      out << "(" << p.begin << ", " << p.end << ")";
    out << "[";
    for (const std::string& name : piece_letter(s, i)) out << " " << name;
    out << " ]" << (p.in_free_space ? "" : " outside") << "  ";
  }
  return out.str();
}

void check_signal(const ObservationSignal& s, const std::vector<Expected>& expected) {
  INFO("signal: " << describe(s));
  REQUIRE(s.pieces.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    INFO("piece " << i);
    const SignalPiece& p = s.pieces[i];
    const Expected& e = expected[i];
    CHECK(p.instant == e.instant);
    CHECK(p.begin == e.begin);
    CHECK(p.end == e.end);
    CHECK(piece_letter(s, i) == e.labels);
    CHECK(p.in_free_space == e.in_free_space);
  }
}

const Polygon kA = rect(2, 2, 4, 4);
const Polygon kB = rect(4, 2, 6, 4);

}  // namespace

TEST_CASE("a segment through a region: the entry and exit instants hold the region (closed set)") {
  const Workspace w = room({{"a", kA}});
  const ObservationSignal s = observation_signal(w, path({{0, {0, 3}}, {10, {10, 3}}}));
  CHECK(s.regions == std::vector<std::string>{"a"});
  check_signal(s, {at(0, {}), during(0, 2, {}), at(2, {"a"}), during(2, 4, {"a"}), at(4, {"a"}), during(4, kInf, {})});
}

TEST_CASE("a segment touching a square region exactly at a corner holds it for one instant") {
  const Workspace w = room({{"a", kA}});
  // Along x + y = 8, which meets the square x, y ∈ [2, 4] only at its corner (4, 4), at t = 2.
  check_signal(observation_signal(w, path({{0, {2, 6}}, {4, {6, 2}}})), {at(0, {}), during(0, 2, {}), at(2, {"a"}), during(2, kInf, {})});
  // Through a corner of a triangle from outside to outside, at a sample point.
  const Workspace tri = room({{"t", {{1, 1}, {3, 1}, {2, 2}}}});
  check_signal(observation_signal(tri, path({{0, {0, 4}}, {1, {2, 2}}, {2, {4, 4}}})),
               {at(0, {}), during(0, 1, {}), at(1, {"t"}), during(1, kInf, {})});
}

TEST_CASE("a segment sliding along an edge of a region holds it on a closed interval") {
  const Workspace w = room({{"a", kA}});
  check_signal(observation_signal(w, path({{0, {0, 4}}, {6, {6, 4}}})),
               {at(0, {}), during(0, 2, {}), at(2, {"a"}), during(2, 4, {"a"}), at(4, {"a"}), during(4, kInf, {})});
  // Starting on the edge and sliding off its end.
  check_signal(observation_signal(w, path({{0, {3, 4}}, {3, {6, 4}}})),
               {at(0, {"a"}), during(0, 1, {"a"}), at(1, {"a"}), during(1, kInf, {})});
  // Sliding along a vertical edge, then on into the region: the labels never change.
  check_signal(observation_signal(w, path({{0, {2, 1}}, {1, {2, 3}}, {2, {3, 3}}})),
               {at(0, {}), during(0, 0.5, {}), at(0.5, {"a"}), during(0.5, kInf, {"a"})});
}

TEST_CASE("two regions sharing an edge: the crossing instant holds both") {
  const Workspace w = room({{"a", kA}, {"b", kB}});
  check_signal(observation_signal(w, path({{0, {0, 3}}, {8, {8, 3}}})),
               {at(0, {}), during(0, 2, {}), at(2, {"a"}), during(2, 4, {"a"}), at(4, {"a", "b"}), during(4, 6, {"b"}),
                at(6, {"b"}), during(6, kInf, {})});
  // Crossing the shared edge at the corner (4, 2), diagonally.
  check_signal(observation_signal(w, path({{0, {3, 3}}, {2, {5, 1}}})),
               {at(0, {"a"}), during(0, 1, {"a"}), at(1, {"a", "b"}), during(1, kInf, {})});
}

TEST_CASE("jumps: the instant reads the target, the left limit is not attained") {
  const Workspace w = room({{"a", kA}});
  // Into the region at t = 1 and out at t = 2.
  check_signal(observation_signal(w, path({{0, {1, 1}}, {1, {1, 1}}, {1, {3, 3}}, {2, {3, 3}}, {2, {8, 8}}})),
               {at(0, {}), during(0, 1, {}), at(1, {"a"}), during(1, 2, {"a"}), at(2, {}), during(2, kInf, {})});
  // Into the region, then driven out: it leaves x = 4 at t = 1 + 1/5.
  check_signal(observation_signal(w, path({{0, {1, 1}}, {1, {1, 1}}, {1, {3, 3}}, {2, {8, 3}}})),
               {at(0, {}), during(0, 1, {}), at(1, {"a"}), during(1, 1.2, {"a"}), at(1.2, {"a"}), during(1.2, kInf, {})});
  // Reaching the boundary as the jump happens: the contact is a left limit only.
  check_signal(observation_signal(w, path({{0, {0, 3}}, {2, {2, 3}}, {2, {8, 8}}})), {at(0, {}), during(0, kInf, {})});
  // Several points at one time: only the last is attained.
  check_signal(observation_signal(w, path({{0, {1, 1}}, {1, {3, 3}}, {1, {1, 1}}})),
               {at(0, {}), during(0, 0.5, {}), at(0.5, {"a"}), during(0.5, 1, {"a"}), at(1, {}), during(1, kInf, {})});
  // A jump at the first instant.
  check_signal(observation_signal(w, path({{0, {1, 1}}, {0, {3, 3}}})), {at(0, {"a"}), during(0, kInf, {"a"})});
}

TEST_CASE("a path starting on a boundary holds the region at its first instant") {
  const Workspace w = room({{"a", kA}});
  check_signal(observation_signal(w, path({{0, {2, 3}}, {2, {0, 3}}})), {at(0, {"a"}), during(0, kInf, {})});
  check_signal(observation_signal(w, path({{0, {2, 3}}, {1, {3, 3}}})), {at(0, {"a"}), during(0, kInf, {"a"})});
  // Standing still on the boundary.
  check_signal(observation_signal(w, path({{0, {4, 4}}, {5, {4, 4}}})), {at(0, {"a"}), during(0, kInf, {"a"})});
}

TEST_CASE("a path through a hole: out of the free space inside it, the hole's boundary is free") {
  // c surrounds the hole: its part in the free space has the hole as a hole.
  const Workspace w = room({{"c", rect(5, 5, 9, 9)}}, {rect(6, 6, 8, 8)});
  check_signal(observation_signal(w, path({{0, {5, 7}}, {4, {9, 7}}})),
               {at(0, {"c"}), during(0, 1, {"c"}), at(1, {"c"}), during(1, 3, {}, false), at(3, {"c"}),
                during(3, kInf, {"c"})});
  // Out through the boundary of the room.
  check_signal(observation_signal(w, path({{0, {9, 1}}, {2, {11, 1}}})),
               {at(0, {}), during(0, 1, {}), at(1, {}), during(1, kInf, {}, false)});
  // Starting outside.
  check_signal(observation_signal(w, path({{0, {-1, 1}}, {2, {1, 1}}})),
               {at(0, {}, false), during(0, 1, {}, false), at(1, {}), during(1, kInf, {})});
}

TEST_CASE("a region abutting a hole holds on their common edge (closed sets, not regularised)") {
  const Workspace w = room({{"d", rect(4, 6, 6, 8)}}, {rect(6, 6, 8, 8)});
  // Up the hole's left edge x = 6, which is d's right edge for y in [6, 8].
  check_signal(observation_signal(w, path({{0, {6, 5}}, {4, {6, 9}}})),
               {at(0, {}), during(0, 1, {}), at(1, {"d"}), during(1, 3, {"d"}), at(3, {"d"}), during(3, kInf, {})});
}

TEST_CASE("half-plane regions: crossings of their lines, a touch at a corner") {
  Workspace w;
  w.boundary = rect(0, 0, 10, 10);
  Region h;
  h.name = "h";  // 7 <= x, y <= 3: [7, 10] x [0, 3]
  h.halfplanes = {{{-1, 0}, 7}, {{0, 1}, -3}, {{1, 0}, -10}, {{0, -1}, 0}};
  Region k;
  k.name = "k";  // x + 2 y >= 16, x <= 10, y <= 10
  k.halfplanes = {{{-1, -2}, 16}, {{1, 0}, -10}, {{0, 1}, -10}};
  w.regions = {h, k};
  w = tlmp::abstraction::make_workspace(std::move(w), "test");
  // Along y = x - 4 through the corner (7, 3) only.
  check_signal(observation_signal(w, path({{0, {5, 1}}, {2.5, {7.5, 3.5}}})), {at(0, {}), during(0, 2, {}), at(2, {"h"}), during(2, kInf, {})});
  check_signal(observation_signal(w, path({{0, {5, 2}}, {4, {9, 2}}})), {at(0, {}), during(0, 2, {}), at(2, {"h"}), during(2, kInf, {"h"})});
  // Along y = 6 into x + 2 y >= 16 at x = 4, on to the room's boundary.
  check_signal(observation_signal(w, path({{0, {0, 6}}, {10, {10, 6}}})), {at(0, {}), during(0, 4, {}), at(4, {"k"}), during(4, kInf, {"k"})});
  // Along the oblique line x + 2 y = 16 itself: on k's boundary throughout.
  check_signal(observation_signal(w, path({{0, {2, 6}}, {1, {2, 7}}, {2, {8, 4}}, {3, {8, 3.5}}})),
               {at(0, {}), during(0, 1, {}), at(1, {"k"}), during(1, 2, {"k"}), at(2, {"k"}), during(2, kInf, {})});
}

TEST_CASE("breakpoints are exact: non-dyadic times are the nearest doubles of the exact ones") {
  const Workspace w = room({{"a", kA}, {"b", kB}});
  // x = 6 t: enters a at 1/3, b at 2/3, leaves b at 1.
  check_signal(observation_signal(w, path({{0, {0, 3}}, {1.5, {9, 3}}})),
               {at(0, {}), during(0, 1.0 / 3, {}), at(1.0 / 3, {"a"}), during(1.0 / 3, 2.0 / 3, {"a"}),
                at(2.0 / 3, {"a", "b"}), during(2.0 / 3, 1, {"b"}), at(1, {"b"}), during(1, kInf, {})});
  // A segment whose end points are not on a simple grid, crossing an oblique edge: the triangle
  // (1, 1), (3, 1), (1, 3) has the edge x + y = 4; x = 0.1 + t·(3.8 − 0.1)/7 on y = 2 meets it
  // at x = 2, t = 7 · 1.9 / 3.7.
  const Workspace tri = room({{"t", {{1, 1}, {3, 1}, {1, 3}}}});
  const ObservationSignal s = observation_signal(tri, path({{0, {0.1, 2}}, {7, {3.8, 2}}}));
  REQUIRE(s.pieces.size() == 6);
  CHECK(s.pieces[2].begin == Approx(7 * 0.9 / 3.7).epsilon(1e-15));
  CHECK(s.pieces[4].begin == Approx(7 * 1.9 / 3.7).epsilon(1e-15));
  CHECK(piece_letter(s, 3) == std::vector<std::string>{"t"});
}

TEST_CASE("the signal is minimal and its pieces are in time order") {
  const Workspace w = room({{"a", kA}, {"b", kB}});
  // Many samples inside one region and outside: only the changes remain.
  TimedPath p;
  for (int i = 0; i <= 100; ++i) p.points.push_back({i * 0.1, {0.5 + i * 0.08, 3}});
  const ObservationSignal s = observation_signal(w, p);
  INFO(describe(s));
  REQUIRE(s.pieces.size() == 8);
  for (std::size_t i = 0; i < s.pieces.size(); ++i) {
    CHECK(s.pieces[i].instant == (i % 2 == 0));
    CHECK(s.pieces[i].begin <= s.pieces[i].end);
    if (i + 1 < s.pieces.size()) CHECK(s.pieces[i].end == s.pieces[i + 1].begin);
  }
  CHECK(s.pieces.back().end == kInf);
  CHECK(s.pieces[2].begin == Approx(1.5 / 0.8));
  CHECK(piece_letter(s, 4) == std::vector<std::string>{"a", "b"});
  // A path that never changes its labels is one instant and one interval.
  check_signal(observation_signal(w, path({{0, {1, 1}}, {1, {1, 8}}, {1, {8, 8}}, {2, {9, 1}}})),
               {at(0, {}), during(0, kInf, {})});
  // A single point.
  check_signal(observation_signal(w, path({{3, {3, 3}}})), {at(3, {"a"}), during(3, kInf, {"a"})});
}

TEST_CASE("right_continuous: every instant reads the interval after it") {
  const Workspace w = room({{"a", kA}, {"b", kB}});
  const ObservationSignal through = observation_signal(w, path({{0, {0, 3}}, {8, {8, 3}}}));
  check_signal(right_continuous(through), {at(0, {}), during(0, 2, {}), at(2, {"a"}), during(2, 4, {"a"}), at(4, {"b"}),
                                           during(4, 6, {"b"}), at(6, {}), during(6, kInf, {})});
  // A touch of one instant disappears.
  const ObservationSignal touch = observation_signal(room({{"a", kA}}), path({{0, {2, 6}}, {4, {6, 2}}}));
  check_signal(right_continuous(touch), {at(0, {}), during(0, kInf, {})});
  // The first instant reads the first interval too.
  const ObservationSignal start = observation_signal(w, path({{0, {2, 3}}, {2, {0, 3}}}));
  check_signal(right_continuous(start), {at(0, {}), during(0, kInf, {})});
  // A slide along an edge keeps its interval.
  const ObservationSignal slide = observation_signal(w, path({{0, {0, 4}}, {3, {3, 4}}, {5, {3, 6}}}));
  check_signal(right_continuous(slide), {at(0, {}), during(0, 2, {}), at(2, {"a"}), during(2, 3, {"a"}), at(3, {}),
                                         during(3, kInf, {})});
  CHECK_THROWS_AS(right_continuous(ObservationSignal{}), std::invalid_argument);
}

TEST_CASE("bad paths are std::invalid_argument") {
  const Workspace w = room({{"a", kA}});
  CHECK_THROWS_AS(observation_signal(w, TimedPath{}), std::invalid_argument);
  CHECK_THROWS_AS(observation_signal(w, path({{1, {1, 1}}, {0.5, {2, 2}}})), std::invalid_argument);
  CHECK_THROWS_AS(observation_signal(w, path({{0, {1, 1}}, {1, {std::nan(""), 2}}})), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The oracle

namespace {

/// A random world: the 8 × 8 room with two fixed holes and 1–4 random squares on the quarter
/// grid (possibly overlapping each other, the holes or the boundary).
Workspace random_world(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> corner(-4, 30);
  std::uniform_int_distribution<int> side(2, 12);
  std::uniform_int_distribution<int> count(1, 4);
  Workspace w;
  w.boundary = rect(0, 0, 8, 8);
  w.holes = {rect(3, 3, 4, 5), rect(5.5, 1, 6.5, 2)};
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    Region r;
    r.name = "r" + std::to_string(i);
    for (;;) {
      const double x = corner(rng) / 4.0;
      const double y = corner(rng) / 4.0;
      const double s = side(rng) / 4.0;
      // Some part in the free space (else the world is invalid).
      const bool in_room = x < 8 && y < 8 && x + s > 0 && y + s > 0;
      const bool in_hole = (x >= 3 && y >= 3 && x + s <= 4 && y + s <= 5) ||
                           (x >= 5.5 && y >= 1 && x + s <= 6.5 && y + s <= 2);
      if (in_room && !in_hole) {
        r.polygon = rect(x, y, x + s, y + s);
        break;
      }
    }
    w.regions.push_back(std::move(r));
  }
  return tlmp::abstraction::make_workspace(std::move(w), "random");
}

/// A random path on the quarter grid whose segments last 1/2, 1 or 2 and move by 0 or ±2^k/4
/// along each axis, with jumps: every breakpoint then falls at a multiple of 1/16 (a crossing
/// of a quarter-grid line at a multiple of 1/8 of a segment, times 1/2, 1 or 2) and every
/// point x(t) at such a time is a double computed exactly.
TimedPath random_path(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> grid(-2, 34);
  std::uniform_int_distribution<int> steps(1, 12);
  std::uniform_int_distribution<int> move(-4, 4);
  std::uniform_int_distribution<int> duration(0, 2);
  std::uniform_int_distribution<int> kind(0, 9);
  TimedPath p;
  double t = 0;
  Point x(grid(rng) / 4.0, grid(rng) / 4.0);
  p.points.push_back({t, x});
  auto displacement = [&] {
    const int m = move(rng);
    return m == 0 ? 0.0 : std::copysign(std::ldexp(1.0, std::abs(m) - 3), m);
  };
  const int n = steps(rng);
  for (int i = 0; i < n; ++i) {
    const int k = kind(rng);
    if (k == 0) {
      x = Point(grid(rng) / 4.0, grid(rng) / 4.0);  // a jump
    } else {
      t += std::ldexp(1.0, duration(rng) - 1);
      if (k != 1) x += Point(displacement(), displacement());  // k == 1: standing still
    }
    p.points.push_back({t, x});
  }
  return p;
}

/// x(t) by linear interpolation, the last point of a time at a jump, the final point held.
Point position(const TimedPath& p, double t) {
  const auto& pts = p.points;
  if (t >= pts.back().t) return pts.back().x;
  std::size_t i = 0;
  while (pts[i + 1].t <= t) ++i;  // the last point at or before t
  const double lambda = (t - pts[i].t) / (pts[i + 1].t - pts[i].t);
  return pts[i].x + lambda * (pts[i + 1].x - pts[i].x);
}

struct Reading {
  std::vector<std::string> labels;
  bool in_free_space;
  bool operator==(const Reading&) const = default;
};

Reading oracle(const Workspace& w, const Point& x) {
  Reading r{{}, tlmp::abstraction::free_space_contains(w, x)};
  for (std::size_t i = 0; i < w.regions.size(); ++i)
    if (tlmp::abstraction::region_contains(w, i, x)) r.labels.push_back(w.regions[i].name);
  return r;
}

/// The piece holding time t (near the last piece that begins at or before t).
std::optional<std::size_t> piece_at(const ObservationSignal& s, double t) {
  const auto after = std::upper_bound(s.pieces.begin(), s.pieces.end(), t,
                                      [](double time, const SignalPiece& p) { return time < p.begin; });
  const std::size_t k = static_cast<std::size_t>(after - s.pieces.begin());
  for (std::size_t i = k >= 2 ? k - 2 : 0; i < std::min(k + 1, s.pieces.size()); ++i) {
    const SignalPiece& p = s.pieces[i];
    if (p.instant ? p.begin == t : (p.begin < t && t < p.end)) return i;
  }
  return std::nullopt;
}

Reading reading_of(const ObservationSignal& s, std::size_t i) { return {piece_letter(s, i), s.pieces[i].in_free_space}; }

std::string path_text(const TimedPath& p) {
  std::ostringstream out;
  for (const TimedPoint& q : p.points) out << "(" << q.t << ": " << q.x.x() << ", " << q.x.y() << ") ";
  return out.str();
}

}  // namespace

TEST_CASE("the signal agrees with region_contains at every time and changes only where it does") {
  tlmp::test::check_property("signal = membership of x(t), minimal", 300, [] {
    const std::uint64_t seed = *rc::gen::noShrink(rc::gen::arbitrary<std::uint64_t>());
    std::mt19937_64 rng(seed);
    const Workspace w = random_world(rng);
    const TimedPath p = random_path(rng);
    const ObservationSignal s = observation_signal(w, p);
    RC_LOG() << "path " << path_text(p) << "\nsignal " << describe(s) << '\n';
    for (const Region& r : w.regions) RC_LOG() << r.name << ": " << r.polygon[0].transpose() << " " << r.polygon[2].transpose() << '\n';

    // Structure: instant, interval, …, interval to +∞, contiguous, from the first time.
    RC_ASSERT(s.pieces.size() % 2 == 0);
    RC_ASSERT(s.pieces.front().begin == p.points.front().t);
    RC_ASSERT(s.pieces.back().end == kInf);
    for (std::size_t i = 0; i < s.pieces.size(); ++i) {
      RC_ASSERT(s.pieces[i].instant == (i % 2 == 0));
      if (i + 1 < s.pieces.size()) RC_ASSERT(s.pieces[i].end == s.pieces[i + 1].begin);
      if (!s.pieces[i].instant) RC_ASSERT(s.pieces[i].begin < s.pieces[i].end);
      // Minimal: every instant after the first differs from one of its neighbours.
      if (s.pieces[i].instant && i > 0)
        RC_ASSERT(!(reading_of(s, i) == reading_of(s, i - 1) && reading_of(s, i) == reading_of(s, i + 1)));
    }
    // Every breakpoint is a multiple of 1/16, so the grid of step 1/64 holds every instant and
    // three points inside every interval: the signal must agree with the oracle on all of it.
    const double end = p.points.back().t + 1;
    for (double t = p.points.front().t; t <= end; t += 1.0 / 64) {
      const std::optional<std::size_t> i = piece_at(s, t);
      RC_ASSERT(i.has_value());
      const Reading expected = oracle(w, position(p, t));
      if (!(reading_of(s, *i) == expected)) {
        RC_FAIL("at t = " + std::to_string(t) + " the signal disagrees with the oracle");
      }
    }
    // And every breakpoint falls on that grid.
    for (const SignalPiece& piece : s.pieces)
      if (piece.instant) RC_ASSERT(std::ldexp(piece.begin, 4) == std::round(std::ldexp(piece.begin, 4)));

    // Entered: each time reads what the signal reads just after it.
    const ObservationSignal e = right_continuous(s);
    for (double t = p.points.front().t; t <= end; t += 1.0 / 64) {
      const std::optional<std::size_t> i = piece_at(e, t);
      const std::optional<std::size_t> j = piece_at(s, t);
      RC_ASSERT(i.has_value() && j.has_value());
      const std::size_t after = s.pieces[*j].instant ? *j + 1 : *j;
      RC_ASSERT(reading_of(e, *i) == reading_of(s, after));
    }
  });
}

TEST_CASE("in general position the signal agrees with region_contains away from its breakpoints") {
  // Oblique edges and non-dyadic breakpoints: random triangles (clipped by a hole), random real
  // paths with jumps. x(t) in doubles is only exact at the samples, so the oracle is asked at
  // the samples' instants and at random times at least 1e-9 away from every breakpoint (a
  // breakpoint the signal missed is not among those, so it is found).
  tlmp::test::check_property("signal = membership of x(t) off the breakpoints", 200, [] {
    const std::uint64_t seed = *rc::gen::noShrink(rc::gen::arbitrary<std::uint64_t>());
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> coordinate(0.5, 7.5);
    Workspace w;
    w.boundary = rect(0, 0, 8, 8);
    w.holes = {rect(3, 3, 4, 5)};
    const int regions = std::uniform_int_distribution<int>(1, 3)(rng);
    while (static_cast<int>(w.regions.size()) < regions) {
      const Point a(coordinate(rng), coordinate(rng)), b(coordinate(rng), coordinate(rng)),
          c(coordinate(rng), coordinate(rng));
      const Point centroid = (a + b + c) / 3;
      const double twice_area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
      const bool centroid_in_hole = centroid.x() >= 3 && centroid.x() <= 4 && centroid.y() >= 3 && centroid.y() <= 5;
      if (std::abs(twice_area) < 1 || centroid_in_hole) continue;
      Region r;
      r.name = "t" + std::to_string(w.regions.size());
      if (std::uniform_int_distribution<int>(0, 1)(rng) == 0) {
        r.polygon = {a, b, c};
      } else {
        // The same triangle as the half-planes left of its edges (counter-clockwise).
        const std::vector<Point> v = twice_area > 0 ? std::vector<Point>{a, b, c} : std::vector<Point>{a, c, b};
        for (std::size_t e = 0; e < 3; ++e) {
          const Point& from = v[e];
          const Point& to = v[(e + 1) % 3];
          const Point d = to - from;
          r.halfplanes.push_back({{d.y(), -d.x()}, d.x() * from.y() - d.y() * from.x()});
        }
      }
      w.regions.push_back(std::move(r));
    }
    w = tlmp::abstraction::make_workspace(std::move(w), "random");
    std::uniform_real_distribution<double> anywhere(-0.5, 8.5);
    std::uniform_real_distribution<double> step(0.05, 2);
    TimedPath p;
    double t = 0;
    p.points.push_back({t, {anywhere(rng), anywhere(rng)}});
    const int n = std::uniform_int_distribution<int>(1, 15)(rng);
    for (int i = 0; i < n; ++i) {
      if (std::uniform_int_distribution<int>(0, 7)(rng) != 0) t += step(rng);  // else a jump
      p.points.push_back({t, {anywhere(rng), anywhere(rng)}});
    }
    const ObservationSignal s = observation_signal(w, p);
    RC_LOG() << "path " << path_text(p) << "\nsignal " << describe(s) << '\n';
    RC_ASSERT(s.pieces.back().end == kInf);
    for (std::size_t i = 0; i < s.pieces.size(); ++i) {
      RC_ASSERT(s.pieces[i].instant == (i % 2 == 0));
      if (i + 1 < s.pieces.size()) RC_ASSERT(s.pieces[i].end == s.pieces[i + 1].begin);
      if (s.pieces[i].instant && i > 0)
        RC_ASSERT(!(reading_of(s, i) == reading_of(s, i - 1) && reading_of(s, i) == reading_of(s, i + 1)));
    }
    // At the samples' times: the last sample of that time is where the robot is.
    for (std::size_t k = 0; k < p.points.size(); ++k) {
      if (k + 1 < p.points.size() && p.points[k + 1].t == p.points[k].t) continue;
      const std::optional<std::size_t> i = piece_at(s, p.points[k].t);
      RC_ASSERT(i.has_value());
      RC_ASSERT(reading_of(s, *i) == oracle(w, p.points[k].x));
    }
    std::vector<double> breakpoints;
    for (const SignalPiece& piece : s.pieces)
      if (piece.instant) breakpoints.push_back(piece.begin);
    std::uniform_real_distribution<double> when(p.points.front().t, p.points.back().t + 1);
    for (int k = 0; k < 400; ++k) {
      const double u = when(rng);
      const bool near = std::any_of(breakpoints.begin(), breakpoints.end(), [&](double b) { return std::abs(u - b) < 1e-9; });
      if (near) continue;
      const std::optional<std::size_t> i = piece_at(s, u);
      RC_ASSERT(i.has_value());
      if (!(reading_of(s, *i) == oracle(w, position(p, u)))) RC_FAIL("at t = " + std::to_string(u) + " the signal disagrees");
    }
  });
}

TEST_CASE("a long simulated-like path: ten thousand samples across the regions") {
  // Not a timing test: it checks that a path of the size simulate writes gives the signal of
  // the same path with the samples strictly inside straight runs removed.
  const Workspace w = room({{"a", kA}, {"b", kB}, {"c", rect(6.5, 6.5, 9, 9)}}, {rect(6, 0.5, 7, 1.5)});
  TimedPath dense;
  TimedPath sparse;
  const std::vector<Point> corners = {{0.5, 3}, {9.5, 3}, {9.5, 8}, {0.5, 8}, {0.5, 3}};
  double t = 0;
  for (std::size_t k = 0; k + 1 < corners.size(); ++k) {
    sparse.points.push_back({t, corners[k]});
    for (int i = 0; i < 2500; ++i) {
      dense.points.push_back({t + i / 250.0, corners[k] + (i / 2500.0) * (corners[k + 1] - corners[k])});
    }
    t += 10;
  }
  sparse.points.push_back({t, corners.back()});
  dense.points.push_back({t, corners.back()});
  const ObservationSignal a = observation_signal(w, dense);
  const ObservationSignal b = observation_signal(w, sparse);
  INFO(describe(b));
  REQUIRE(a.pieces.size() == b.pieces.size());
  CHECK(b.pieces.size() == 12);
  for (std::size_t i = 0; i < a.pieces.size(); ++i) {
    CHECK(a.pieces[i].labels == b.pieces[i].labels);
    CHECK(a.pieces[i].begin == Approx(b.pieces[i].begin).margin(1e-9));
  }
}

TEST_CASE("a periodic path: the cycle starts at an instant of its own and the last point is never reached") {
  const Workspace w = room({{"a", kA}});
  // Out of a and back in along y = 3: 0 → (3, 3) in a at t = 3 … (0, 3) at t = 6, repeating
  // from t = 1 (x = 1, inside a segment): the last point (0, 3) is a left limit.
  TimedPath p = path({{0, {0, 3}}, {3, {3, 3}}, {6, {0, 3}}});
  p.cycle_from = 1;
  const ObservationSignal s = observation_signal(w, p);
  REQUIRE(s.cycle_start);
  CHECK(*s.cycle_start == 2);
  check_signal(s, {at(0, {}), during(0, 1, {}), at(1, {}), during(1, 2, {}), at(2, {"a"}), during(2, 4, {"a"}),
                   at(4, {"a"}), during(4, 6, {})});
  // From a sample's time: the instant at t = 3 starts the cycle, although the labels around it
  // are the same (it is kept, not merged).
  p.cycle_from = 3;
  const ObservationSignal at_sample = observation_signal(w, p);
  REQUIRE(at_sample.cycle_start);
  CHECK(at_sample.pieces[*at_sample.cycle_start].begin == 3);
  CHECK(at_sample.pieces[*at_sample.cycle_start].instant);
  CHECK(at_sample.pieces.back().end == 6);
  // The right-continuous reading keeps the cycle's start.
  const ObservationSignal rc = right_continuous(at_sample);
  REQUIRE(rc.cycle_start);
  CHECK(rc.pieces[*rc.cycle_start].begin == 3);
  // cycle_from must lie in [first, last).
  p.cycle_from = 6;
  CHECK_THROWS_AS(observation_signal(w, p), std::invalid_argument);
}
