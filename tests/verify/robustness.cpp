#include <rapidcheck.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "support/property.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/verify/continuous.hpp"
#include "tlmp/verify/signal.hpp"
#include "tlmp/verify/trajectory.hpp"

namespace {

using tlmp::abstraction::Point;
using tlmp::abstraction::Polygon;
using tlmp::abstraction::Region;
using tlmp::abstraction::Workspace;
using tlmp::logic::Formula;
using tlmp::verify::TimedPath;
using tlmp::verify::TimedPoint;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

Formula ltl(const char* text) { return tlmp::logic::parse_formula_or_throw(text); }

Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Region region(std::string name, Polygon polygon) {
  Region r;
  r.name = std::move(name);
  r.polygon = std::move(polygon);
  return r;
}

// 10 × 8 with a square hole; `ring` surrounds the hole (its part in the free space has a hole),
// `ell` is non-convex, `corner` overlaps the hole's corner (non-convex once clipped) and `ring`,
// `box` is a plain square.
const Workspace& world() {
  static const Workspace w = [] {
    Workspace input;
    input.name = "robustness";
    input.boundary = rect(0, 0, 10, 8);
    input.holes = {rect(4, 3, 6, 5)};
    input.regions = {
        region("ring", rect(3, 2, 7, 6)),
        region("ell", {{0.5, 0.5}, {3, 0.5}, {3, 1.5}, {1.5, 1.5}, {1.5, 4}, {0.5, 4}}),
        region("corner", rect(5.5, 4.5, 8, 7)),
        region("box", rect(8, 6, 9.5, 7.5)),
    };
    return tlmp::abstraction::make_workspace(std::move(input), "robustness-test");
  }();
  return w;
}

const std::vector<std::string> kPropositions = {"ring", "ell", "corner", "box"};

// ---- the brute-force oracle of the signed distance ----
// Closed membership by ray casting plus an on-edge test, and the boundary of (region ∩ free
// space) sampled densely: points of the region's edges that lie in the free space, and points of
// the free space's edges that lie in the region.

double segment_distance(const Point& x, const Point& a, const Point& b) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double l2 = dx * dx + dy * dy;
  double s = ((x.x() - a.x()) * dx + (x.y() - a.y()) * dy) / l2;
  s = std::clamp(s, 0.0, 1.0);
  return std::hypot(x.x() - (a.x() + s * dx), x.y() - (a.y() + s * dy));
}

bool on_edge(const Polygon& p, const Point& x) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (segment_distance(x, p[k], p[(k + 1) % p.size()]) < 1e-9) return true;
  }
  return false;
}

bool strictly_inside(const Polygon& p, const Point& x) {
  bool inside = false;
  for (std::size_t k = 0, j = p.size() - 1; k < p.size(); j = k++) {
    const Point& a = p[k];
    const Point& b = p[j];
    if ((a.y() > x.y()) != (b.y() > x.y()) &&
        x.x() < (b.x() - a.x()) * (x.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside && !on_edge(p, x);
}

bool closed_inside(const Polygon& p, const Point& x) {
  return on_edge(p, x) || strictly_inside(p, x);
}

bool in_free(const Workspace& w, const Point& x) {
  if (!closed_inside(w.boundary, x)) return false;
  for (const auto& hole : w.holes) {
    if (strictly_inside(hole, x)) return false;
  }
  return true;
}

bool in_region(const Workspace& w, std::size_t r, const Point& x) {
  return closed_inside(w.regions[r].polygon, x) && in_free(w, x);
}

constexpr double kBoundaryStep = 0.01;

std::vector<Point> sample_ring(const Polygon& p) {
  std::vector<Point> out;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point& a = p[k];
    const Point& b = p[(k + 1) % p.size()];
    const int n = static_cast<int>(std::ceil((b - a).norm() / kBoundaryStep));
    for (int j = 0; j <= n; ++j) out.push_back(a + (static_cast<double>(j) / n) * (b - a));
  }
  return out;
}

std::vector<Point> region_boundary_samples(const Workspace& w, std::size_t r) {
  std::vector<Point> out;
  for (const Point& x : sample_ring(w.regions[r].polygon)) {
    if (in_free(w, x)) out.push_back(x);
  }
  std::vector<Polygon> free_edges = w.holes;
  free_edges.push_back(w.boundary);
  for (const Polygon& ring : free_edges) {
    for (const Point& x : sample_ring(ring)) {
      if (closed_inside(w.regions[r].polygon, x)) out.push_back(x);
    }
  }
  return out;
}

double brute_distance(const std::vector<Point>& boundary, const Point& x) {
  double best = kInfinity;
  for (const Point& b : boundary) best = std::min(best, std::hypot(b.x() - x.x(), b.y() - x.y()));
  return best;
}

TEST_CASE("signed_distance agrees with a brute-force oracle", "[robustness]") {
  const Workspace& w = world();
  REQUIRE(w.regions[0].in_free_space.size() == 1);
  REQUIRE(w.regions[0].in_free_space[0].holes.size() == 1);  // ring has the hole inside
  const double tolerance = kBoundaryStep;
  for (std::size_t r = 0; r < w.regions.size(); ++r) {
    const auto boundary = region_boundary_samples(w, r);
    int inside = 0;
    for (double x = -0.45; x < 10.5; x += 0.23) {
      for (double y = -0.45; y < 8.5; y += 0.23) {
        const Point p(x, y);
        const double sd = tlmp::verify::signed_distance(w, r, p);
        const double oracle = brute_distance(boundary, p);
        INFO(w.regions[r].name << " at (" << x << ", " << y << "): " << sd << " vs " << oracle);
        CHECK(std::abs(std::abs(sd) - oracle) <= tolerance);
        if (oracle > tolerance) {
          CHECK((sd > 0) == in_region(w, r, p));
          inside += sd > 0;
        }
      }
    }
    CHECK(inside > 0);
  }
  // On the boundary, a vertex of the clipped ring that is a corner of the hole.
  CHECK(tlmp::verify::signed_distance(w, 0, Point(4, 3)) == Approx(0).margin(1e-12));
  CHECK(tlmp::verify::signed_distance(w, 3, Point(8.75, 6.75)) == Approx(0.75));
  CHECK(tlmp::verify::signed_distance(w, 3, Point(11.5, 6.75)) == Approx(-2));
}

TEST_CASE("signed_distance rejects a bad region index", "[robustness][errors]") {
  CHECK_THROWS_AS(tlmp::verify::signed_distance(world(), 4, Point(1, 1)), std::out_of_range);
  CHECK_THROWS_WITH(tlmp::verify::signed_distance(world(), 9, Point(1, 1)), Catch::Contains("9"));
}

// ---- robustness on hand-built paths ----

TimedPath path(std::vector<TimedPoint> points, std::optional<double> cycle_from = std::nullopt) {
  TimedPath p;
  p.points = std::move(points);
  p.cycle_from = cycle_from;
  return p;
}

TEST_CASE("robustness of hand-built paths", "[robustness]") {
  const Workspace& w = world();
  const double res = 0.05;
  // Straight along y = 7 into the middle of box, then held there.
  const TimedPath into_box = path({{0, Point(1, 7)}, {10, Point(8.75, 6.75)}});
  CHECK(tlmp::verify::robustness(w, ltl("F box"), into_box, res) == Approx(0.75));
  CHECK(tlmp::verify::robustness(w, ltl("G !box"), into_box, res) == Approx(-0.75));
  CHECK(tlmp::verify::robustness(w, ltl("F G box"), into_box, res) == Approx(0.75));
  CHECK(tlmp::verify::robustness(w, ltl("box"), into_box, res) == Approx(-7));
  CHECK(tlmp::verify::robustness(w, ltl("!box"), into_box, res) == Approx(7));
  // Entering a closed region through its boundary: !box U box is robust by 0 only.
  CHECK(std::abs(tlmp::verify::robustness(w, ltl("!box U box"), into_box, res)) <= res);
  CHECK(tlmp::verify::robustness(w, ltl("true"), into_box, res) == kInfinity);
  CHECK(tlmp::verify::robustness(w, ltl("false"), into_box, res) == -kInfinity);

  // A jump at the first instant: the robot is at the second point from t = 0 on.
  const TimedPath jump_first = path({{0, Point(8.75, 6.75)}, {0, Point(1, 7)}, {1, Point(1, 7)}});
  CHECK(tlmp::verify::robustness(w, ltl("F box"), jump_first, res) == Approx(-7));
  // A jump later on: its target is where the robot is, the point before is the left limit.
  const TimedPath jump_later = path({{0, Point(1, 7)}, {1, Point(1, 7)}, {1, Point(8.75, 6.75)}});
  CHECK(tlmp::verify::robustness(w, ltl("F G box"), jump_later, res) == Approx(0.75));
  CHECK(tlmp::verify::robustness(w, ltl("box"), jump_later, res) == Approx(-7));
}

TEST_CASE("robustness of periodic paths", "[robustness]") {
  const Workspace& w = world();
  const double res = 0.05;
  // From (1, 7) into box, then back to x(cycle_from) and round again.
  const TimedPath laps = path({{0, Point(1, 7)}, {10, Point(8.75, 6.75)}}, 0.0);
  CHECK(tlmp::verify::robustness(w, ltl("G F box"), laps, res) == Approx(0.75));
  CHECK(tlmp::verify::robustness(w, ltl("F G box"), laps, res) == Approx(-7));
  CHECK(tlmp::verify::robustness(w, ltl("G F !box"), laps, res) == Approx(7));
  // The cycle from t = 5, x(5) = (4.875, 6.875): 3.125 left of box.
  const TimedPath half = path({{0, Point(1, 7)}, {10, Point(8.75, 6.75)}}, 5.0);
  CHECK(tlmp::verify::robustness(w, ltl("F G !box"), half, res) == Approx(-0.75));
  CHECK(tlmp::verify::robustness(w, ltl("F G box"), half, res) == Approx(-3.125));
  // Nearest to ell: its corner (1.5, 4), seen from the first segment.
  const double to_ell = segment_distance(Point(1.5, 4), Point(1, 7), Point(8.75, 6.75));
  CHECK(tlmp::verify::robustness(w, ltl("G !ell"), half, res) == Approx(to_ell).margin(res / 2));
  // Of a jump at the end, only the left limit is reached: the robot is back at x(cycle_from).
  const TimedPath end_jump =
      path({{0, Point(1, 7)}, {10, Point(8.75, 6.75)}, {10, Point(1, 1)}}, 0.0);
  CHECK(tlmp::verify::robustness(w, ltl("F ell"), end_jump, res) ==
        Approx(-to_ell).margin(res / 2));
  CHECK_THROWS_AS(tlmp::verify::robustness(w, ltl("F box"),
                                           path({{0, Point(1, 7)}, {1, Point(2, 7)}}, 1.0), res),
                  std::invalid_argument);
}

TEST_CASE("robustness rejects bad input", "[robustness][errors]") {
  const Workspace& w = world();
  const TimedPath p = path({{0, Point(1, 7)}, {1, Point(2, 7)}});
  CHECK_THROWS_AS(tlmp::verify::robustness(w, ltl("F box"), p, 0), std::invalid_argument);
  CHECK_THROWS_AS(tlmp::verify::robustness(w, ltl("F box"), p, -1), std::invalid_argument);
  CHECK_THROWS_AS(tlmp::verify::robustness(w, ltl("F box"), p, std::nan("")),
                  std::invalid_argument);
  CHECK_THROWS_WITH(tlmp::verify::robustness(w, ltl("F X box"), p, 0.1), Catch::Contains("next"));
  CHECK_THROWS_WITH(tlmp::verify::robustness(w, ltl("F goal"), p, 0.1), Catch::Contains("'goal'"));
  CHECK_THROWS_AS(tlmp::verify::robustness(w, ltl("F box"), TimedPath{}, 0.1),
                  std::invalid_argument);
  const TimedPath backwards = path({{1, Point(1, 7)}, {0, Point(2, 7)}});
  CHECK_THROWS_AS(tlmp::verify::robustness(w, ltl("F box"), backwards, 0.1), std::invalid_argument);
  CHECK_THROWS_WITH(tlmp::verify::robustness(w, ltl("F box"), p, 1e-12),
                    Catch::Contains("too fine"));
}

// ---- properties on random paths ----

// A random path in (and slightly around) the workspace: a few segments, some jumps (two points at
// one time, never two in a row), possibly one at the start.
TimedPath random_path() {
  const auto count = static_cast<std::size_t>(*rc::gen::inRange(1, 7));
  TimedPath p;
  double t = 0;
  bool previous_jump = false;
  for (std::size_t k = 0; k < count; ++k) {
    const double x = *rc::gen::inRange(-20, 1021) / 100.0;
    const double y = *rc::gen::inRange(-20, 821) / 100.0;
    const bool jump = k > 0 && !previous_jump && *rc::gen::inRange(0, 4) == 0;
    if (k > 0 && !jump) t += *rc::gen::inRange(1, 5);
    p.points.push_back({t, Point(x, y)});
    previous_jump = jump;
  }
  const double first = p.points.front().t, last = p.points.back().t;
  if (last > first && *rc::gen::arbitrary<bool>()) {
    // Either a point's time or a time inside a segment.
    const auto k =
        static_cast<std::size_t>(*rc::gen::inRange<int>(0, static_cast<int>(p.points.size())));
    const double at = p.points[k].t;
    p.cycle_from = at < last && *rc::gen::arbitrary<bool>()
                       ? at
                       : first + (last - first) * *rc::gen::inRange(0, 100) / 100.0;
  }
  return p;
}

std::string describe(const TimedPath& p) {
  std::ostringstream out;
  for (const auto& q : p.points) out << "(" << q.t << ": " << q.x.x() << ", " << q.x.y() << ") ";
  if (p.cycle_from) out << "cycle from " << *p.cycle_from;
  return out.str();
}

// Where the robot is at the times ≥ `from`, densely: every segment of positive duration sampled
// at `step` (both ends, the far one being a left limit at a jump), and the final point when it is
// held forever.
std::vector<Point> dense_positions(const TimedPath& p, double step, double from = -kInfinity) {
  std::vector<Point> out;
  for (std::size_t k = 0; k + 1 < p.points.size(); ++k) {
    const auto& a = p.points[k];
    const auto& b = p.points[k + 1];
    if (a.t == b.t || b.t <= from) continue;
    const double s0 = std::max(0.0, (from - a.t) / (b.t - a.t));
    const Point start = a.x + s0 * (b.x - a.x);
    const int n = std::max(1, static_cast<int>(std::ceil((b.x - start).norm() / step)));
    for (int j = 0; j <= n; ++j)
      out.push_back(start + (static_cast<double>(j) / n) * (b.x - start));
  }
  if (!p.cycle_from) out.push_back(p.points.back().x);
  return out;
}

TEST_CASE("robustness of single temporal operators is within resolution / 2 of dense sampling",
          "[robustness][property]") {
  tlmp::test::check_property("F r, G !r, G r, G F r, F G r", 150, [] {
    const Workspace& w = world();
    const TimedPath p = random_path();
    const auto r = static_cast<std::size_t>(*rc::gen::inRange(0, 4));
    const double res = *rc::gen::inRange(4, 40) / 100.0;
    RC_LOG() << "path " << describe(p) << "\nregion " << kPropositions[r] << " resolution " << res
             << '\n';
    const auto extremes = [&](double from) {
      double sup = -kInfinity, inf = kInfinity;
      for (const Point& x : dense_positions(p, res / 16, from)) {
        const double d = tlmp::verify::signed_distance(w, r, x);
        sup = std::max(sup, d);
        inf = std::min(inf, d);
      }
      return std::pair{sup, inf};
    };
    const auto [sup, inf] = extremes(-kInfinity);
    // What recurs forever: the cycle, or the final point held.
    const auto [sup_recurring, inf_recurring] = extremes(p.cycle_from.value_or(p.points.back().t));
    const Formula a = Formula::ap(kPropositions[r]);
    // The robustness is within res / 2 of the true extremes, the dense sampling within res / 32.
    const double slack = res / 2 + res / 32 + 1e-9;
    const auto rho = [&](Formula f) { return tlmp::verify::robustness(w, f, p, res); };
    RC_ASSERT(std::abs(rho(Formula::F(a)) - sup) <= slack);
    RC_ASSERT(std::abs(rho(Formula::G(Formula::Not(a))) + sup) <= slack);
    RC_ASSERT(std::abs(rho(Formula::G(a)) - inf) <= slack);
    RC_ASSERT(std::abs(rho(Formula::G(Formula::F(a))) - sup_recurring) <= slack);
    RC_ASSERT(std::abs(rho(Formula::F(Formula::G(a))) - inf_recurring) <= slack);
  });
}

Formula random_formula(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto size = static_cast<std::size_t>(1 + seed % 12);
  return tlmp::logic::random_formula(rng, kPropositions, size,
                                     tlmp::logic::OperatorWeights::ltl_without_next());
}

TEST_CASE("robustness of negations and conjunctions", "[robustness][property]") {
  tlmp::test::check_property("rho(!f) = -rho(f), rho(f & g) = min, rho(f | g) = max", 150, [] {
    const Workspace& w = world();
    const TimedPath p = random_path();
    const Formula f = random_formula(*rc::gen::arbitrary<std::uint64_t>());
    const Formula g = random_formula(*rc::gen::arbitrary<std::uint64_t>());
    RC_LOG() << "path " << describe(p) << "\nf " << f << "\ng " << g << '\n';
    const double res = 0.1;
    const double rf = tlmp::verify::robustness(w, f, p, res);
    const double rg = tlmp::verify::robustness(w, g, p, res);
    RC_ASSERT(tlmp::verify::robustness(w, Formula::Not(f), p, res) == -rf);
    // The smart constructors turn f & !f into false (and f | !f into true): no longer min / max.
    const Formula conjunction = Formula::And({f, g});
    if (!conjunction.is_ff() || f.is_ff() || g.is_ff()) {
      RC_ASSERT(tlmp::verify::robustness(w, conjunction, p, res) == std::min(rf, rg));
    }
    const Formula disjunction = Formula::Or({f, g});
    if (!disjunction.is_tt() || f.is_tt() || g.is_tt()) {
      RC_ASSERT(tlmp::verify::robustness(w, disjunction, p, res) == std::max(rf, rg));
    }
  });
}

TEST_CASE("a robustness beyond the resolution decides the continuous verdict",
          "[robustness][property]") {
  tlmp::test::check_property("rho > res => satisfied, rho < -res => violated", 200, [] {
    const Workspace& w = world();
    const TimedPath p = random_path();
    const Formula f = random_formula(*rc::gen::arbitrary<std::uint64_t>());
    const double res = *rc::gen::inRange(2, 30) / 100.0;
    RC_LOG() << "path " << describe(p) << "\nformula " << f << " resolution " << res << '\n';
    // A periodic path is checked once the observation signal reads its cycle (signal.hpp).
    if (p.cycle_from && !tlmp::verify::observation_signal(w, p).cycle_start) return;
    tlmp::verify::VerifyOptions options;
    options.robustness_resolution = res;
    const auto verdict = tlmp::verify::verify_trajectory(w, f, p, options);
    RC_ASSERT(verdict.robustness.has_value());
    RC_ASSERT(*verdict.robustness == tlmp::verify::robustness(w, f, p, res));
    RC_LOG() << "rho " << *verdict.robustness << " holds " << verdict.formula_holds << '\n';
    if (*verdict.robustness > res) RC_ASSERT(verdict.formula_holds);
    if (*verdict.robustness < -res) RC_ASSERT(!verdict.formula_holds);
  });
}

// ---- the verdict of a trajectory ----

TEST_CASE("verify_trajectory: verdict, failure, free space and default resolution",
          "[robustness]") {
  const Workspace& w = world();
  // Into box and held there; on the way along y = 7 it crosses corner (x in [5.5, 8]).
  const TimedPath into_box = path({{0, Point(1, 7)}, {10, Point(8.75, 6.75)}});
  const auto reached = tlmp::verify::verify_trajectory(w, ltl("F G box"), into_box);
  CHECK(reached.satisfied);
  CHECK(reached.formula_holds);
  CHECK_FALSE(reached.failure);
  CHECK_FALSE(reached.leaves_free_space_at);
  CHECK(reached.robustness_resolution == Approx(std::sqrt(164.0) / 200));
  REQUIRE(reached.robustness);
  CHECK(*reached.robustness == Approx(0.75));
  CHECK(reached.duration == 10);
  CHECK(reached.pieces >= 6);

  const auto avoided = tlmp::verify::verify_trajectory(w, ltl("G !corner"), into_box);
  CHECK_FALSE(avoided.satisfied);
  REQUIRE(avoided.failure);
  CHECK(avoided.failure->subformula == ltl("!corner"));
  CHECK(avoided.failure->instant);  // entering the closed region at its edge x = 5.5
  CHECK(avoided.failure->time == Approx(10 * 4.5 / 7.75));
  REQUIRE(avoided.robustness);
  CHECK(*avoided.robustness < 0);

  // Through the hole: the formula may hold, the verdict does not.
  const TimedPath through_hole = path({{0, Point(3.5, 4)}, {2, Point(6.5, 4)}});
  tlmp::verify::VerifyOptions no_robustness;
  no_robustness.robustness = false;
  const auto crossed =
      tlmp::verify::verify_trajectory(w, ltl("F ring"), through_hole, no_robustness);
  CHECK(crossed.formula_holds);
  CHECK_FALSE(crossed.satisfied);
  REQUIRE(crossed.leaves_free_space_at);
  CHECK(*crossed.leaves_free_space_at == Approx(2 * 0.5 / 3));
  CHECK_FALSE(crossed.robustness);

  // Leaving ring at its outer edge: a U !a under both conventions.
  const TimedPath leave = path({{0, Point(3.5, 2.5)}, {1, Point(2.5, 2.5)}});
  CHECK_FALSE(tlmp::verify::verify_trajectory(w, ltl("ring U !ring"), leave).formula_holds);
  tlmp::verify::VerifyOptions entered;
  entered.boundaries = tlmp::verify::BoundaryConvention::Entered;
  CHECK(tlmp::verify::verify_trajectory(w, ltl("ring U !ring"), leave, entered).formula_holds);

  CHECK_THROWS_AS(tlmp::verify::verify_trajectory(w, ltl("F X box"), into_box),
                  std::invalid_argument);
  CHECK_THROWS_WITH(tlmp::verify::verify_trajectory(w, ltl("F goal"), into_box),
                    Catch::Contains("'goal'"));
}

}  // namespace
