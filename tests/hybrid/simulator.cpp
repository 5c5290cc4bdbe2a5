// The CVODE simulator (hybrid/simulator.hpp): crossings found by root finding against closed
// forms — constant fields (ray–segment intersection), rotations (cos/sin and a bisection on the
// closed form), the terminal field k (c − x) (exponential decay) — crossings followed through
// a hand-built strip of triangles (located by Triangulation::locate, not by the simulator),
// samples, the exit controllers' certified exit edge and time bound, bad input and statistics.
#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/property.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/hybrid/controller.hpp"
#include "tlmp/hybrid/simulator.hpp"

namespace {

using namespace tlmp;
using namespace tlmp::hybrid;
using abstraction::EdgeKind;
using abstraction::Triangle;
using abstraction::Triangulation;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// One triangle, every edge a boundary wall; the vertices are put counter-clockwise.
Triangulation single_triangle(Point a, Point b, Point c) {
  if (cross(b - a, c - a) < 0) std::swap(b, c);
  Triangle t;
  t.vertex = {0, 1, 2};
  t.edge_kind = {EdgeKind::Boundary, EdgeKind::Boundary, EdgeKind::Boundary};
  return Triangulation({a, b, c}, {t}, {}, {{}}, true);
}

/// The strip [0, n] × [0, 1] cut into unit squares, each split by its diagonal from (k+1, 0) to
/// (k, 1): triangle 2k = (b_k, b_{k+1}, t_k), triangle 2k+1 = (b_{k+1}, t_{k+1}, t_k), with
/// b_k = (k, 0) (vertex 2k) and t_k = (k, 1) (vertex 2k+1). The far right edge is a hole wall.
Triangulation strip(int n) {
  std::vector<Point> v;
  for (int k = 0; k <= n; ++k) {
    v.emplace_back(k, 0);
    v.emplace_back(k, 1);
  }
  const auto b = [](int k) { return static_cast<std::uint32_t>(2 * k); };
  const auto top = [](int k) { return static_cast<std::uint32_t>(2 * k + 1); };
  const auto id = [](int i) { return TriangleId(static_cast<std::uint32_t>(i)); };
  std::vector<Triangle> triangles;
  for (int k = 0; k < n; ++k) {
    Triangle lower;
    lower.vertex = {b(k), b(k + 1), top(k)};
    lower.neighbour = {id(2 * k + 1), k > 0 ? std::optional(id(2 * k - 1)) : std::nullopt,
                       std::nullopt};
    lower.edge_kind = {EdgeKind::Interior, k > 0 ? EdgeKind::Interior : EdgeKind::Boundary,
                       EdgeKind::Boundary};
    Triangle upper;
    upper.vertex = {b(k + 1), top(k + 1), top(k)};
    upper.neighbour = {std::nullopt, id(2 * k),
                       k + 1 < n ? std::optional(id(2 * k + 2)) : std::nullopt};
    upper.edge_kind = {EdgeKind::Boundary, EdgeKind::Interior,
                       k + 1 < n ? EdgeKind::Interior : EdgeKind::Hole};
    triangles.push_back(lower);
    triangles.push_back(upper);
  }
  return Triangulation(v, triangles, {}, {{}}, true);
}

std::array<Point, 3> corners(const Triangulation& t, TriangleId q) {
  const Triangle& tri = t.triangle(q);
  return {t.vertices()[tri.vertex[0]], t.vertices()[tri.vertex[1]], t.vertices()[tri.vertex[2]]};
}

/// Signed distance of x from the line of edge j (from v[j+1] to v[j+2]), positive inside.
double inside_distance(const std::array<Point, 3>& v, int j, const Point& x) {
  const Point& a = v[(j + 1) % 3];
  const Point& b = v[(j + 2) % 3];
  return cross(b - a, x - a) / (b - a).norm();
}

TriangleId locate(const Triangulation& t, const Point& x) {
  const auto loc = t.locate(x);
  REQUIRE(loc.kind == abstraction::Location::Kind::Interior);
  return *loc.triangle;
}

/// First exit of the ray x0 + s·g from the triangle: the smallest s > 0 at which the ray meets
/// an edge segment (Cramer's rule on x0 + s g = a + r (b − a)), for every edge.
std::array<double, 3> ray_exit_times(const std::array<Point, 3>& v, const Point& x0,
                                     const Point& g) {
  std::array<double, 3> s{};
  for (int j = 0; j < 3; ++j) {
    const Point& a = v[(j + 1) % 3];
    const Eigen::Vector2d d = v[(j + 2) % 3] - a;
    const double det = cross(g, d);
    s[j] = std::numeric_limits<double>::infinity();
    if (det == 0) continue;
    const double time = cross(a - x0, d) / det;
    const double along = cross(x0 - a, g) / cross(d, g);
    if (time > 0 && along >= -1e-12 && along <= 1 + 1e-12) s[j] = time;
  }
  return s;
}

double gen_coordinate(int lo, int hi) {
  return *rc::gen::inRange(lo * 1000, hi * 1000) / 1000.0;
}

/// A random point strictly inside v (barycentric weights ≥ 0.02 before normalising).
Point gen_interior(const std::array<Point, 3>& v) {
  const double w0 = *rc::gen::inRange(20, 1000) / 1000.0;
  const double w1 = *rc::gen::inRange(20, 1000) / 1000.0;
  const double w2 = *rc::gen::inRange(20, 1000) / 1000.0;
  return (w0 * v[0] + w1 * v[1] + w2 * v[2]) / (w0 + w1 + w2);
}

/// A random triangle around a random centre: three directions about 120° apart (jittered),
/// three radii; never degenerate, whatever RapidCheck's size.
std::array<Point, 3> gen_triangle(int centre_range, double radius_min, double radius_max) {
  const Point c(gen_coordinate(-centre_range, centre_range), gen_coordinate(-centre_range, centre_range));
  double a = *rc::gen::inRange(0, 6283) / 1000.0;
  std::array<Point, 3> v;
  for (Point& p : v) {
    const double r = radius_min + (radius_max - radius_min) * *rc::gen::inRange(0, 1001) / 1000.0;
    p = c + r * Point(std::cos(a), std::sin(a));
    a += 2 * std::numbers::pi / 3 + *rc::gen::inRange(-500, 501) / 1000.0;
  }
  return v;
}

double min_angle_degrees(const std::array<Point, 3>& v) {
  double smallest = 180;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d a = v[(i + 1) % 3] - v[i], b = v[(i + 2) % 3] - v[i];
    smallest = std::min(smallest, std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0)) *
                                      180 / std::numbers::pi);
  }
  return smallest;
}

AffineField constant_field(const Point& g) {
  AffineField f;
  f.g = g;
  return f;
}

/// u(x) = ω J (x − c), J the rotation by +90°: circles around c at angular speed ω.
AffineField rotation(const Point& c, double omega) {
  AffineField f;
  f.F << 0, -omega, omega, 0;
  f.g = -f.F * c;
  return f;
}

Point rotated(const Point& c, double omega, const Point& x0, double t) {
  const double a = omega * t;
  const Eigen::Vector2d r = x0 - c;
  return c + Point(std::cos(a) * r.x() - std::sin(a) * r.y(), std::sin(a) * r.x() + std::cos(a) * r.y());
}

/// Runs f with file descriptor 2 redirected to a temporary file; what was written there.
template <class F>
std::string captured_stderr(F&& f) {
  std::fflush(stderr);
  char path[] = "/tmp/tlmp_simulator_stderrXXXXXX";
  const int fd = mkstemp(path);
  REQUIRE(fd >= 0);
  const int saved = dup(2);
  dup2(fd, 2);
  try {
    f();
  } catch (...) {
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    close(fd);
    std::remove(path);
    throw;
  }
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  close(fd);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::remove(path);
  return text.str();
}

}  // namespace

TEST_CASE("constant fields: the crossing time, point and edge match the ray's exit", "[simulator]") {
  tlmp::test::check_property("random triangles and directions", 500, [] {
    std::array<Point, 3> v = gen_triangle(10, 0.5, 8);
    RC_PRE(min_angle_degrees(v) > 5);
    const Triangulation t = single_triangle(v[0], v[1], v[2]);
    v = corners(t, TriangleId(0));
    const Point x0 = gen_interior(v);
    const double angle = *rc::gen::inRange(0, 62832) / 10000.0;
    const double speed = *rc::gen::inRange(100, 3000) / 1000.0;
    const Point g = speed * Point(std::cos(angle), std::sin(angle));
    const double t0 = gen_coordinate(-5, 5);

    const auto exit = ray_exit_times(v, x0, g);
    const double s_star = *std::min_element(exit.begin(), exit.end());
    RC_ASSERT(std::isfinite(s_star));

    Simulator sim(t);
    const RunResult r = sim.run(constant_field(g), t0, x0, TriangleId(0), t0 + s_star + 1, false);
    RC_ASSERT(r.reason == StopReason::HitWall);
    RC_ASSERT(r.crossings.size() == 1u);
    const Crossing& c = r.crossings[0];
    RC_ASSERT(std::abs(c.t - (t0 + s_star)) <= 1e-9);
    RC_ASSERT((c.x - (x0 + s_star * g)).norm() <= 1e-9);
    // The edge hit first (either one when the ray leaves through a vertex).
    RC_ASSERT(exit[c.edge] <= s_star + 1e-9);
    RC_ASSERT(c.from == TriangleId(0));
    RC_ASSERT(!c.to.has_value());
    RC_ASSERT(r.t == c.t);
    RC_ASSERT(r.x == c.x);
    // Where the robot stops lies in the closed free space, by exact point location (the root
    // is only accurate to the integration error; the simulator moves it onto the triangle).
    RC_ASSERT(t.locate(c.x).kind != tlmp::abstraction::Location::Kind::Outside);
  });
}

TEST_CASE("rotation: samples follow the closed form (cos, sin)", "[simulator]") {
  const Point c(1, 2);
  const double omega = 1.3;
  // Circumradius 10, inradius 5 around c: the circle of radius 3 never meets an edge.
  std::array<Point, 3> v;
  for (int k = 0; k < 3; ++k) {
    const double a = std::numbers::pi / 2 + 2 * std::numbers::pi * k / 3;
    v[k] = c + 10 * Point(std::cos(a), std::sin(a));
  }
  const Triangulation t = single_triangle(v[0], v[1], v[2]);
  SimulatorOptions options;
  options.output_dt = 0.05;
  Simulator sim(t, options);
  const Point x0 = c + Point(3, 0);
  const double t_end = 4 * std::numbers::pi;
  std::vector<Sample> samples;
  const RunResult r = sim.run(rotation(c, omega), 0, x0, TriangleId(0), t_end, false, &samples);
  CHECK(r.reason == StopReason::ReachedTime);
  CHECK(r.crossings.empty());
  CHECK(r.t == t_end);
  REQUIRE(samples.size() == static_cast<std::size_t>(std::ceil(t_end / 0.05)) + 1);
  double worst = 0;
  for (const Sample& s : samples) worst = std::max(worst, (s.x - rotated(c, omega, x0, s.t)).norm());
  CHECK(worst <= 1e-8);
  CHECK((r.x - rotated(c, omega, x0, t_end)).norm() <= 1e-8);
}

TEST_CASE("rotation: the crossing time matches the closed form", "[simulator]") {
  SECTION("a known angle: t* = π/3 − acos(2/3)") {
    // Circumradius 4, inradius 2 around c; start at radius 3 on the way to the edge whose
    // normal is at 150°: the circle meets that edge's line at 150° − acos(2/3).
    const Point c(-2, 0.5);
    std::array<Point, 3> v;
    for (int k = 0; k < 3; ++k) {
      const double a = std::numbers::pi / 2 + 2 * std::numbers::pi * k / 3;
      v[k] = c + 4 * Point(std::cos(a), std::sin(a));
    }
    const Triangulation t = single_triangle(v[0], v[1], v[2]);
    Simulator sim(t);
    const Point x0 = c + Point(0, 3);
    const RunResult r = sim.run(rotation(c, 1), 0, x0, TriangleId(0), 10, false);
    REQUIRE(r.reason == StopReason::HitWall);
    REQUIRE(r.crossings.size() == 1u);
    const double t_star = std::numbers::pi / 3 - std::acos(2.0 / 3.0);
    CHECK(std::abs(r.crossings[0].t - t_star) <= 1e-9);
    CHECK((r.crossings[0].x - rotated(c, 1, x0, t_star)).norm() <= 1e-8);
    // The edge from the 90° vertex to the 210° vertex: opposite the 330° vertex.
    const auto w = corners(t, TriangleId(0));
    const int edge = r.crossings[0].edge;
    const Point mid = (w[(edge + 1) % 3] + w[(edge + 2) % 3]) / 2;
    CHECK((mid - (c + 2 * Point(std::cos(5 * std::numbers::pi / 6), std::sin(5 * std::numbers::pi / 6)))).norm() < 1e-12);
  }

  tlmp::test::check_property("random centres, speeds and starts: bisection on the closed form", 150, [] {
    const Point c(gen_coordinate(-5, 5), gen_coordinate(-5, 5));
    std::array<Point, 3> v;
    const double phase = *rc::gen::inRange(0, 6283) / 1000.0;
    for (int k = 0; k < 3; ++k) {
      const double a = phase + 2 * std::numbers::pi * k / 3 + *rc::gen::inRange(-300, 300) / 1000.0;
      v[k] = c + *rc::gen::inRange(2000, 5000) / 1000.0 * Point(std::cos(a), std::sin(a));
    }
    const Triangulation t = single_triangle(v[0], v[1], v[2]);
    v = corners(t, TriangleId(0));
    const Point x0 = gen_interior(v);
    const double omega = (*rc::gen::element(-1, 1)) * *rc::gen::inRange(500, 2000) / 1000.0;
    const double r0 = (x0 - c).norm();
    RC_PRE(r0 > 0.05);  // not at the centre, where the field vanishes (Converged)
    // No grazing: the circle is well clear of, or well across, every edge line.
    for (int j = 0; j < 3; ++j) RC_PRE(std::abs(inside_distance(v, j, c) - r0) > 0.1);

    // Oracle: scan the closed form for the first step outside, then bisect that edge's distance.
    const double period = 2 * std::numbers::pi / std::abs(omega);
    const double scan = 1e-2;  // excursions outside last ≥ 0.2 (no grazing): none is skipped
    std::optional<double> t_star;
    for (double s = scan; s <= period + scan && !t_star; s += scan) {
      const Point x = rotated(c, omega, x0, s);
      for (int j = 0; j < 3; ++j) {
        if (inside_distance(v, j, x) >= 0) continue;
        double lo = s - scan, hi = s;
        for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
          const double mid = (lo + hi) / 2;
          (inside_distance(v, j, rotated(c, omega, x0, mid)) < 0 ? hi : lo) = mid;
        }
        if (!t_star || hi < *t_star) t_star = hi;
      }
    }
    // Tighter than the defaults: a linear field's crossing time inherits the integration error
    // divided by the normal speed (about 2e-8 at the defaults for the shallowest crossings
    // here, below 1e-10 at rtol = 1e-12; docs/hybrid.md).
    SimulatorOptions options;
    options.rtol = 1e-12;
    options.atol = 1e-14;
    Simulator sim(t, options);
    const double t_end = 1.5 * period;
    const RunResult r = sim.run(rotation(c, omega), 0, x0, TriangleId(0), t_end, false);
    if (!t_star) {
      RC_ASSERT(r.reason == StopReason::ReachedTime);
      RC_ASSERT(r.crossings.empty());
      return;
    }
    RC_ASSERT(r.reason == StopReason::HitWall);
    RC_ASSERT(r.crossings.size() == 1u);
    RC_ASSERT(std::abs(r.crossings[0].t - *t_star) <= 1e-9);
    RC_ASSERT((r.crossings[0].x - rotated(c, omega, x0, *t_star)).norm() <= 1e-8);
  });
}

namespace {

struct ExpectedCrossing {
  double t;
  TriangleId from;
  std::optional<TriangleId> to;
};

/// Every crossing of the ray x0 + s g (g.x() > 0) through the strip, in order, from the
/// strip's lines (verticals x = k, diagonals x + y = k + 1), the triangles on either side
/// located by Triangulation::locate; the last one is the right end wall.
std::vector<ExpectedCrossing> strip_crossings(const Triangulation& t, int n, const Point& x0,
                                              const Point& g, double t0) {
  std::vector<double> s;
  for (int k = 1; k < n; ++k) s.push_back((k - x0.x()) / g.x());
  for (int k = 0; k < n; ++k) s.push_back((k + 1 - x0.x() - x0.y()) / (g.x() + g.y()));
  const double wall = (n - x0.x()) / g.x();
  std::erase_if(s, [&](double si) { return si <= 0 || si >= wall; });
  std::sort(s.begin(), s.end());
  s.push_back(wall);
  std::vector<ExpectedCrossing> expected;
  double before = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    ExpectedCrossing e;
    e.t = t0 + s[i];
    e.from = locate(t, x0 + (before + s[i]) / 2 * g);
    if (i + 1 < s.size()) e.to = locate(t, x0 + (s[i] + s[i + 1]) / 2 * g);
    expected.push_back(e);
    before = s[i];
  }
  return expected;
}

}  // namespace

TEST_CASE("constant field through a strip: every crossing in order, then the end wall", "[simulator]") {
  const int n = 5;
  const Triangulation t = strip(n);
  const Point x0(0.2, 0.3);
  const Point g(1, 0.07);
  const double t0 = 0.5;
  const auto expected = strip_crossings(t, n, x0, g, t0);
  REQUIRE(expected.size() == 2 * n);  // n − 1 verticals, n diagonals, the wall

  Simulator sim(t);
  std::vector<Sample> samples;
  const RunResult r = sim.run(constant_field(g), t0, x0, locate(t, x0), t0 + 100, false, &samples);
  REQUIRE(r.reason == StopReason::HitWall);
  REQUIRE(r.crossings.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Crossing& c = r.crossings[i];
    INFO("crossing " << i);
    CHECK(std::abs(c.t - expected[i].t) <= 1e-9);
    CHECK((c.x - (x0 + (c.t - t0) * g)).norm() <= 1e-9);
    CHECK(c.from == expected[i].from);
    CHECK(c.to == expected[i].to);
    // The reported edge is the one the point lies on, and `to` is the neighbour across it.
    CHECK(std::abs(inside_distance(corners(t, c.from), c.edge, c.x)) <= 1e-9);
    CHECK(t.triangle(c.from).neighbour[c.edge] == c.to);
  }
  CHECK(t.triangle(r.crossings.back().from).edge_kind[r.crossings.back().edge] == EdgeKind::Hole);
  CHECK(r.triangle == expected.back().from);
  CHECK(std::abs(r.x.x() - n) <= 1e-9);

  SECTION("the same walk one crossing at a time, each run starting on the edge just crossed") {
    Simulator step(t);
    double time = t0;
    Point x = x0;
    TriangleId q = locate(t, x0);
    std::vector<Crossing> walked;
    for (std::size_t i = 0; i <= expected.size(); ++i) {
      const RunResult ri = step.run(constant_field(g), time, x, q, t0 + 100, true);
      REQUIRE(ri.crossings.size() == 1u);
      walked.push_back(ri.crossings[0]);
      if (ri.reason == StopReason::HitWall) break;
      REQUIRE(ri.reason == StopReason::Crossed);
      CHECK(ri.triangle == *ri.crossings[0].to);
      time = ri.t;
      x = ri.x;
      q = ri.triangle;
    }
    REQUIRE(walked.size() == expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      INFO("crossing " << i);
      CHECK(std::abs(walked[i].t - expected[i].t) <= 1e-9);
      CHECK(walked[i].from == expected[i].from);
      CHECK(walked[i].to == expected[i].to);
    }
  }
}

TEST_CASE("stop_at_crossing ends the run at the first crossing", "[simulator]") {
  const Triangulation t = strip(3);
  Simulator sim(t);
  const Point x0(0.1, 0.2);
  const Point g(0.5, 0.25);
  // First line met: the diagonal x + y = 1 at s = 0.7 / 0.75.
  const double s = 0.7 / 0.75;
  std::vector<Sample> samples;
  const RunResult r = sim.run(constant_field(g), 0, x0, TriangleId(0), 50, true, &samples);
  REQUIRE(r.reason == StopReason::Crossed);
  REQUIRE(r.crossings.size() == 1u);
  CHECK(std::abs(r.t - s) <= 1e-9);
  CHECK((r.x - (x0 + s * g)).norm() <= 1e-9);
  CHECK(r.crossings[0].from == TriangleId(0));
  CHECK(r.crossings[0].edge == 0);
  CHECK(r.crossings[0].to == TriangleId(1));
  CHECK(r.triangle == TriangleId(1));
  CHECK(samples.back().t == r.t);
  CHECK(samples.back().x == r.x);
}

TEST_CASE("a start on an edge or a vertex, leaving at once", "[simulator]") {
  const Triangulation t = strip(3);
  Simulator sim(t);
  SECTION("on the diagonal of triangle 0, the field pointing into triangle 1") {
    const Point x0(0.5, 0.5);
    const RunResult r = sim.run(constant_field(Point(1, 0.2)), 2, x0, TriangleId(0), 20, true);
    REQUIRE(r.reason == StopReason::Crossed);
    REQUIRE(r.crossings.size() == 1u);
    CHECK(r.crossings[0].t == 2);
    CHECK(r.crossings[0].x == x0);
    CHECK(r.crossings[0].edge == 0);
    CHECK(r.triangle == TriangleId(1));
  }
  SECTION("on the same diagonal as seen from triangle 1, the field pointing inwards") {
    const Point x0(0.5, 0.5);
    const Point g(1, 0.2);
    const RunResult r = sim.run(constant_field(g), 2, x0, TriangleId(1), 20, true);
    REQUIRE(r.reason == StopReason::Crossed);
    // Next line: the vertical x = 1 at s = 0.5.
    CHECK(std::abs(r.t - 2.5) <= 1e-9);
    CHECK(r.crossings[0].from == TriangleId(1));
    CHECK(r.triangle == locate(t, x0 + 0.6 * g));
  }
  SECTION("on the vertex (1, 0), walking around it into the triangle the field points into") {
    const Point x0(1, 0);
    const Point g(1, 0.4);
    const RunResult r = sim.run(constant_field(g), 0, x0, TriangleId(0), 20, false);
    REQUIRE(r.reason == StopReason::HitWall);
    REQUIRE(r.crossings.size() >= 3u);
    // The zero-time crossings end in the triangle the ray enters.
    std::size_t k = 0;
    while (k < r.crossings.size() && r.crossings[k].t == 0) ++k;
    REQUIRE(k >= 1u);
    REQUIRE(k < r.crossings.size());
    CHECK(r.crossings[k - 1].to == locate(t, x0 + 0.01 * g));
    CHECK(r.crossings[k].from == locate(t, x0 + 0.01 * g));
    // Then the diagonal x + y = 2 at s = 1/1.4, …, and the end wall x = 3 at s = 2.
    CHECK(std::abs(r.crossings[k].t - 1 / 1.4) <= 1e-9);
    CHECK(std::abs(r.t - 2) <= 1e-9);
  }
}

TEST_CASE("a field along an edge: no endless ping-pong between its two triangles", "[simulator]") {
  const Triangulation t = strip(2);
  Simulator sim(t);
  // Sliding along the diagonal x + y = 1 (shared by triangles 0 and 1) to the corner (0, 1).
  for (const TriangleId q : {TriangleId(0), TriangleId(1)}) {
    INFO("start in triangle " << q);
    const RunResult r = sim.run(constant_field(Point(-1, 1)), 0, Point(0.5, 0.5), q, 10, false);
    CHECK(r.reason == StopReason::HitWall);
    CHECK(std::abs(r.t - 0.5) <= 1e-9);
    CHECK((r.x - Point(0, 1)).norm() <= 1e-9);
    // Rounding may let it cross the diagonal back and forth a few times (each crossing costs
    // a CVODE step, so it is bounded), but only on the diagonal, and never at one instant.
    CHECK(r.crossings.size() <= 20u);
    for (std::size_t i = 0; i + 1 < r.crossings.size(); ++i) {
      CHECK(std::abs(r.crossings[i].x.x() + r.crossings[i].x.y() - 1) <= 1e-12);
      CHECK(r.crossings[i + 1].t > r.crossings[i].t);
    }
  }
}

TEST_CASE("terminal field k (c − x): Converged near c, samples on the exponential", "[simulator]") {
  tlmp::test::check_property("random triangles, gains and starts", 60, [] {
    std::array<Point, 3> v = gen_triangle(5, 0.5, 5);
    const Triangulation t = single_triangle(v[0], v[1], v[2]);
    v = corners(t, TriangleId(0));
    const Point c = (v[0] + v[1] + v[2]) / 3;
    const double k = *rc::gen::inRange(200, 10000) / 1000.0;
    AffineField field;
    field.F = -k * Eigen::Matrix2d::Identity();
    field.g = k * c;
    const Point x0 = gen_interior(v);
    RC_PRE((x0 - c).norm() > 0.01);
    SimulatorOptions options;
    options.output_dt = 0.1;
    Simulator sim(t, options);
    std::vector<Sample> samples;
    const RunResult r = sim.run(field, 0, x0, TriangleId(0), 1000, false, &samples);
    RC_ASSERT(r.reason == StopReason::Converged);
    RC_ASSERT(r.crossings.empty());
    RC_ASSERT((r.x - c).norm() * k < options.halt_speed);
    // Global error of the integration over the ~ln(10^7)/k time units of decay. CVODE bounds
    // each step's local error by rtol · |x_i| + atol (rtol 1e-10, atol 1e-12), and |x| is of
    // the order of |c| + |x0 - c|, not of |x0 - c| alone: with c about 5 away from the origin,
    // 2e-8 has been seen for |x0 - c| = 0.2. The errors add up over the steps (a contracting
    // flow damps but does not undo them): at most 3.2e-9 per unit of 1 + |c| + |x0 - c| was
    // seen in 3,000 cases, so the bound is 1e-8 per unit.
    const double scale = 1 + c.norm() + (x0 - c).norm();
    for (const Sample& s : samples) {
      const double error = (s.x - (c + std::exp(-k * s.t) * (x0 - c))).norm();
      RC_ASSERT(error <= 1e-8 * scale);
    }
    // Converged is reported at the first output point whose numerical speed |u(x)| is below
    // halt_speed: the sample before the last one is still at or above it.
    RC_ASSERT(samples.size() >= 2u);
    const Sample& before = samples[samples.size() - 2];
    RC_ASSERT(samples.back().t - before.t <= options.output_dt * (1 + 1e-12));
    RC_ASSERT(field(before.x).norm() >= options.halt_speed);
    RC_ASSERT(field(r.x).norm() < options.halt_speed);
  });
}

TEST_CASE("samples: on the output grid, increasing, with every crossing point and the end", "[simulator]") {
  const int n = 4;
  const Triangulation t = strip(n);
  SimulatorOptions options;
  options.output_dt = 0.13;
  Simulator sim(t, options);
  const double t0 = 0.25;
  const Point x0(0.3, 0.6);
  const Point g(0.8, -0.1);
  std::vector<Sample> samples;
  const RunResult r = sim.run(constant_field(g), t0, x0, locate(t, x0), t0 + 2.9, false, &samples);
  REQUIRE(r.reason == StopReason::ReachedTime);
  REQUIRE(r.crossings.size() >= 3u);
  REQUIRE(samples.front().t == t0);
  CHECK(samples.front().x == x0);
  CHECK(samples.back().t == t0 + 2.9);
  CHECK(samples.back().x == r.x);
  CHECK((r.x - (x0 + 2.9 * g)).norm() <= 1e-9);
  for (std::size_t i = 1; i < samples.size(); ++i) CHECK(samples[i].t > samples[i - 1].t);
  for (const Crossing& c : r.crossings) {
    const bool present = std::any_of(samples.begin(), samples.end(),
                                     [&](const Sample& s) { return s.t == c.t && s.x == c.x; });
    CHECK(present);
  }
  // The rest are exactly the grid points t0 + k·dt below t_end, each once.
  std::vector<double> grid;
  for (const Sample& s : samples) {
    const bool crossing = std::any_of(r.crossings.begin(), r.crossings.end(),
                                      [&](const Crossing& c) { return c.t == s.t; });
    if (!crossing && s.t != t0 + 2.9) grid.push_back(s.t);
    CHECK((s.x - (x0 + (s.t - t0) * g)).norm() <= 1e-9);
  }
  const std::size_t points = static_cast<std::size_t>(std::floor(2.9 / 0.13)) + 1;  // k = 0 …
  REQUIRE(grid.size() == points);
  for (std::size_t k = 0; k < points; ++k) CHECK(std::abs(grid[k] - (t0 + k * 0.13)) <= 1e-12);

  SECTION("appended to a non-empty vector without repeating the start") {
    std::vector<Sample> more = {{-1, Point(9, 9)}};
    sim.run(constant_field(g), t0, x0, locate(t, x0), t0 + 0.2, false, &more);
    // The output point t0 + 0.13, the crossing of x + y = 1 at t0 + 0.1/0.7, the end.
    REQUIRE(more.size() == 4u);
    CHECK(more[1].t == t0 + 0.13);
    CHECK(std::abs(more[2].t - (t0 + 0.1 / 0.7)) <= 1e-9);
    CHECK(more[3].t == t0 + 0.2);
  }
}

namespace {

abstraction::Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// A 6 × 4 room with one square hole, triangulated with refinement.
Triangulation small_world() {
  abstraction::Workspace w;
  w.name = "room";
  w.boundary = rect(0, 0, 6, 4);
  w.holes = {rect(2, 1.5, 3, 2.5)};
  abstraction::Polygon hole = w.holes[0];
  std::reverse(hole.begin(), hole.end());
  w.free_space = {{w.boundary, {hole}}};
  abstraction::MeshOptions mesh;
  mesh.max_area = 0.6;
  mesh.min_angle = 20;
  return abstraction::triangulate(w, mesh);
}

}  // namespace

TEST_CASE("exit controllers: every start leaves through the exit edge within h0/δ", "[simulator]") {
  const Triangulation t = small_world();
  REQUIRE(t.num_triangles() > 10);
  Simulator sim(t);
  tlmp::test::check_property("random triangles, exit edges and starts", 300, [&] {
    const auto q = TriangleId(*rc::gen::inRange<std::uint32_t>(0, static_cast<std::uint32_t>(t.num_triangles())));
    std::vector<int> interior;  // a wall cannot be an exit
    for (int j = 0; j < 3; ++j)
      if (t.triangle(q).edge_kind[j] == EdgeKind::Interior) interior.push_back(j);
    RC_PRE(!interior.empty());
    const int exit_edge = *rc::gen::elementOf(interior);
    const ExitController controller = make_exit_controller(t, q, exit_edge);
    const Point x0 = gen_interior(corners(t, q));
    const double t0 = gen_coordinate(0, 10);
    const double bound = controller.exit_time_bound();
    const RunResult r = sim.run(controller.field, t0, x0, q, t0 + bound * (1 + 1e-6) + 1e-9, true);
    RC_ASSERT(r.reason == StopReason::Crossed);
    RC_ASSERT(r.crossings[0].to == t.triangle(q).neighbour[exit_edge]);
    RC_ASSERT(r.crossings.size() == 1u);
    RC_ASSERT(r.crossings[0].edge == exit_edge);
    RC_ASSERT(r.crossings[0].from == q);
    RC_ASSERT(r.crossings[0].t - t0 <= bound * (1 + 1e-9));
    RC_ASSERT(std::abs(inside_distance(corners(t, q), exit_edge, r.crossings[0].x)) <= 1e-9);
  });
}

TEST_CASE("bad input: the documented exceptions with messages", "[simulator]") {
  const Triangulation t = strip(2);
  Simulator sim(t);
  const AffineField g = constant_field(Point(1, 0));
  const auto message_of = [&](auto&& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no std::invalid_argument";
  };
  SECTION("a start point outside its triangle") {
    const std::string m = message_of([&] { sim.run(g, 0, Point(0.9, 0.9), TriangleId(0), 1, false); });
    CHECK_THAT(m, Catch::Contains("outside triangle 0") && Catch::Contains("(0.9"));
  }
  SECTION("t_end before t0") {
    CHECK_THAT(message_of([&] { sim.run(g, 2, Point(0.2, 0.2), TriangleId(0), 1, false); }),
               Catch::Contains("before t0"));
  }
  SECTION("a non-finite start point or field") {
    CHECK_THAT(message_of([&] { sim.run(g, 0, Point(std::nan(""), 0.2), TriangleId(0), 1, false); }),
               Catch::Contains("not finite"));
    AffineField bad = g;
    bad.F(0, 1) = std::numeric_limits<double>::infinity();
    CHECK_THAT(message_of([&] { sim.run(bad, 0, Point(0.2, 0.2), TriangleId(0), 1, false); }),
               Catch::Contains("non-finite"));
  }
  SECTION("a triangle that does not exist") {
    CHECK_THAT(message_of([&] { sim.run(g, 0, Point(0.2, 0.2), TriangleId(7), 1, false); }),
               Catch::Contains("triangle 7 does not exist"));
  }
  SECTION("bad options") {
    SimulatorOptions o;
    o.output_dt = 0;
    CHECK_THAT(message_of([&] { Simulator s(t, o); }), Catch::Contains("output_dt"));
    o = {};
    o.output_dt = -1;
    CHECK_THAT(message_of([&] { Simulator s(t, o); }), Catch::Contains("output_dt"));
    o = {};
    o.rtol = 0;
    CHECK_THAT(message_of([&] { Simulator s(t, o); }), Catch::Contains("rtol"));
    o = {};
    o.max_steps = 0;
    CHECK_THAT(message_of([&] { Simulator s(t, o); }), Catch::Contains("max_steps"));
  }
  SECTION("a tiny step limit: SimulationError naming the limit and the place, nothing on stderr") {
    SimulatorOptions o;
    o.max_steps = 5;
    const Triangulation big = single_triangle(Point(-20, -20), Point(20, -20), Point(0, 30));
    Simulator limited(big, o);
    std::string what;
    const std::string printed = captured_stderr([&] {
      try {
        limited.run(rotation(Point(0, 0), 1), 0, Point(1, 0), TriangleId(0), 100, false);
      } catch (const SimulationError& e) {
        what = e.what();
      }
    });
    CHECK_THAT(what, Catch::Contains("step limit") && Catch::Contains("max_steps = 5") &&
                         Catch::Contains("triangle 0") && Catch::Contains("t = "));
    CHECK(printed.empty());
    // The simulator is still usable afterwards.
    const RunResult r = limited.run(constant_field(Point(1, 0)), 0, Point(1, 0), TriangleId(0), 0.04, false);
    CHECK(r.reason == StopReason::ReachedTime);
    CHECK((r.x - Point(1.04, 0)).norm() <= 1e-12);
  }
  SECTION("a CVODE failure: SimulationError with the flag name, nothing on stderr") {
    SimulatorOptions o;
    o.rtol = 1e-300;
    o.atol = 1e-300;
    Simulator strict(t, o);
    std::string what;
    const std::string printed = captured_stderr([&] {
      try {
        strict.run(rotation(Point(0.5, 0.3), 1), 0, Point(0.3, 0.3), TriangleId(0), 1, false);
      } catch (const SimulationError& e) {
        what = e.what();
      }
    });
    CHECK_THAT(what, Catch::Contains("CV_TOO_MUCH_ACC") && Catch::Contains("triangle 0"));
    CHECK(printed.empty());
  }
}

TEST_CASE("statistics: steps, right-hand sides, root evaluations and crossings accumulate", "[simulator]") {
  const Triangulation t = strip(4);
  Simulator sim(t);
  CHECK(sim.stats().steps == 0);
  const Point x0(0.2, 0.3);
  const RunResult first = sim.run(constant_field(Point(1, 0.05)), 0, x0, TriangleId(0), 100, false);
  const SimulatorStats after_first = sim.stats();
  CHECK(after_first.steps > 0);
  CHECK(after_first.rhs_evaluations >= after_first.steps);
  CHECK(after_first.root_evaluations > 0);
  CHECK(after_first.crossings == first.crossings.size());
  const RunResult second = sim.run(rotation(Point(0.5, 0.5), 2), 0, Point(0.3, 0.3), TriangleId(0), 5, false);
  CHECK(sim.stats().steps > after_first.steps);
  CHECK(sim.stats().rhs_evaluations > after_first.rhs_evaluations);
  CHECK(sim.stats().crossings == first.crossings.size() + second.crossings.size());
  CHECK(sim.options().output_dt == SimulatorOptions{}.output_dt);
}
