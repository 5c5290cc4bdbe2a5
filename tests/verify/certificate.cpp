// The bisimulation certificate (verify/certificate.hpp): every controller of the example worlds
// certified (algebraically everywhere, numerically on example1 and a sample of office);
// deliberately broken controllers rejected with the right condition, vertex, edge and value —
// the expected values computed here from the test's own normals and norms; the numerical check
// catching a broken field by itself; random triangles (RapidCheck) certified both ways with the
// flow witness optimal against a dense sampling of directions; plan_controllers on hand-made
// plans with U-turns; a hand-made triangulation that is not observation preserving reported.
#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/property.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/hybrid/controller.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/planning/plan.hpp"
#include "tlmp/verify/certificate.hpp"

namespace {

namespace ab = tlmp::abstraction;
namespace hy = tlmp::hybrid;
namespace pl = tlmp::planning;
namespace ve = tlmp::verify;
using ab::Point;
using ab::TriangleId;
using ve::Condition;

constexpr double kPi = std::numbers::pi;

std::filesystem::path worlds_dir() {
  return std::filesystem::path(TLMP_BENCHMARKS_DIR).parent_path() / "worlds";
}

struct World {
  ab::Workspace w;
  ab::Triangulation t;
};

const World& example1() {
  static const World world = [] {
    ab::Workspace w = ab::load_world(worlds_dir() / "example1.json");
    ab::Triangulation t = ab::triangulate(w, w.mesh);
    return World{std::move(w), std::move(t)};
  }();
  return world;
}

const World& office() {
  static const World world = [] {
    ab::Workspace w = ab::load_world(worlds_dir() / "office.json");
    ab::Triangulation t = ab::triangulate(w, w.mesh);
    return World{std::move(w), std::move(t)};
  }();
  return world;
}

// ---- the test's own geometry ----

std::array<Point, 3> vertices_of(const ab::Triangulation& t, TriangleId q) {
  std::array<Point, 3> v;
  for (int i = 0; i < 3; ++i) v[i] = t.vertices()[t.triangle(q).vertex[i]];
  return v;
}

/// Unit normal of edge j, oriented away from v_j (no orientation assumed).
Point outward_normal(const std::array<Point, 3>& v, int j) {
  const Point a = v[(j + 1) % 3];
  const Point d = v[(j + 2) % 3] - a;
  Point n = Point(-d.y(), d.x()).normalized();
  return n.dot(v[j] - a) > 0 ? Point(-n) : n;
}

/// The number of interior edges (each counted from both sides): the oracle of all_controllers.
std::size_t interior_edge_sides(const ab::Triangulation& t) {
  std::size_t n = 0;
  for (const ab::Triangle& tri : t.triangles()) {
    for (int e = 0; e < 3; ++e) n += tri.neighbour[e] && tri.edge_kind[e] == ab::EdgeKind::Interior ? 1 : 0;
  }
  return n;
}

/// The first triangle with an interior edge, and that edge.
std::pair<TriangleId, int> some_exit(const ab::Triangulation& t, std::size_t skip = 0) {
  for (std::size_t k = 0; k < t.num_triangles(); ++k) {
    const ab::Triangle& tri = t.triangles()[k];
    for (int e = 0; e < 3; ++e) {
      if (tri.neighbour[e] && tri.edge_kind[e] == ab::EdgeKind::Interior && skip-- == 0) {
        return {TriangleId(static_cast<std::uint32_t>(k)), e};
      }
    }
  }
  FAIL("no interior edge");
  return {};
}

TriangleId successor_of(const ab::Triangulation& t, const hy::ExitController& c) {
  return *t.triangle(c.triangle).neighbour[c.exit_edge];
}

std::vector<const ve::Violation*> with(const std::vector<ve::Violation>& found, Condition c) {
  std::vector<const ve::Violation*> result;
  for (const ve::Violation& v : found) {
    if (v.condition == c) result.push_back(&v);
  }
  return result;
}

std::string conditions_of(const std::vector<ve::Violation>& found) {
  std::string s;
  for (const ve::Violation& v : found) s += std::string(ve::condition_name(v.condition)) + ": " + v.message + "\n";
  return s;
}

/// The controller with new vertex velocities and the field they interpolate.
hy::ExitController with_velocities(hy::ExitController c, const std::array<Point, 3>& u) {
  c.vertex_velocity = u;
  c.field = hy::interpolate(c.vertex, u);
  return c;
}

ve::CertificateOptions quick_numerical() {
  ve::CertificateOptions options;
  options.edge_points = 2;
  options.interior_points = 3;
  return options;
}

// ---- the example worlds ----

TEST_CASE("every controller of example1 is certified, algebraically and numerically") {
  const World& world = example1();
  const std::vector<ve::ControllerUse> uses = ve::all_controllers(world.t);
  REQUIRE(uses.size() == interior_edge_sides(world.t) + world.t.num_triangles());
  ve::CertificateOptions options = quick_numerical();
  const ve::CertificateReport report = ve::check_controllers(world.t, world.w, uses, options);
  INFO(ve::report_text(report));
  CHECK(report.ok());
  CHECK(report.observation_preserving);
  CHECK(report.exit_controllers == interior_edge_sides(world.t));
  CHECK(report.terminal_controllers == world.t.num_triangles());
  CHECK(report.certificates.size() == uses.size());
  // Runs: 3 vertices + 2 non-exit edges (exit) or 3 edges (terminal) × edge_points + interior.
  const std::size_t per_exit = 3 + 2 * options.edge_points + options.interior_points;
  const std::size_t per_terminal = 3 + 3 * options.edge_points + options.interior_points;
  CHECK(report.numerical_runs == report.exit_controllers * per_exit + report.terminal_controllers * per_terminal);
  // The exit controllers were built with the default invariance margin 0.05 u_max: the
  // certificate must find at least that much for them (terminal controllers: some), and no
  // velocity beyond u_max.
  const hy::ControllerOptions& c = options.controllers;
  CHECK(report.min_invariance_margin > 0);
  for (const ve::ControllerCertificate& cert : report.certificates) {
    if (cert.use.successor) CHECK(cert.invariance_margin >= c.invariance_margin * c.u_max * (1 - 1e-9));
  }
  CHECK(report.min_input_margin >= 0);
  CHECK(report.min_exit_speed > 0);
  CHECK(report.min_flow_margin >= report.min_exit_speed * (1 - 1e-12));
  CHECK(std::isfinite(report.max_exit_time_bound));
  for (const ve::ControllerCertificate& cert : report.certificates) {
    CHECK(cert.certified);
    if (!cert.use.successor) {
      // u = k (c − x): the equilibrium is the centroid, the least barycentric coordinate 1/3.
      CHECK((cert.equilibrium - world.t.triangle(cert.use.triangle).centroid).norm() < 1e-9);
      CHECK(cert.equilibrium_barycentric_min == Approx(1.0 / 3));
      CHECK(cert.max_eigenvalue_real < 0);
      continue;
    }
    // The exit-time bound h0 / δ with h0 computed here; the longest run took no longer.
    const auto v = vertices_of(world.t, cert.use.triangle);
    const int e = *cert.exit_edge;
    const double h0 = outward_normal(v, e).dot(v[(e + 1) % 3] - v[e]);
    CHECK(cert.exit_time_bound == Approx(h0 / cert.exit_speed).epsilon(1e-12));
    CHECK(cert.numerical_worst <= cert.exit_time_bound * (1 + 1e-6));
    CHECK(cert.numerical_worst > 0);
    CHECK(world.t.triangle(cert.use.triangle).neighbour[e] == cert.use.successor);
  }
}

TEST_CASE("every controller of office is certified algebraically, a sample numerically") {
  const World& world = office();
  const std::vector<ve::ControllerUse> uses = ve::all_controllers(world.t);
  ve::CertificateOptions options;
  options.numerical = false;
  const ve::CertificateReport algebraic = ve::check_controllers(world.t, world.w, uses, options);
  INFO(ve::report_text(algebraic));
  CHECK(algebraic.ok());
  CHECK(algebraic.numerical_runs == 0);
  CHECK(algebraic.exit_controllers + algebraic.terminal_controllers == uses.size());
  std::vector<ve::ControllerUse> sample;
  for (std::size_t k = 0; k < uses.size(); k += 9) sample.push_back(uses[k]);
  const ve::CertificateReport numerical = ve::check_controllers(world.t, world.w, sample, quick_numerical());
  INFO(ve::report_text(numerical));
  CHECK(numerical.ok());
  CHECK(numerical.numerical_runs > 0);
}

// ---- broken controllers ----

TEST_CASE("a vertex velocity turned out of a non-exit edge is an invariance violation naming it") {
  const ab::Triangulation& t = example1().t;
  const hy::ControllerOptions options;
  for (std::size_t skip : {0, 7, 23}) {
    const auto [q, e] = some_exit(t, skip);
    const hy::ExitController good = hy::make_exit_controller(t, q, e, options);
    REQUIRE(ve::check_exit_controller(t, good, successor_of(t, good), options).empty());
    const auto v = vertices_of(t, q);
    for (int j = 0; j < 3; ++j) {
      if (j == e) continue;
      // The vertex on edge j and on the exit edge; its new velocity points half out of edge j,
      // half out of the exit edge, well within u_max.
      const int i = 3 - e - j;
      const Point n_j = outward_normal(v, j);
      const Point n_e = outward_normal(v, e);
      std::array<Point, 3> u = good.vertex_velocity;
      u[i] = 0.5 * options.u_max * (n_j + n_e).normalized();
      const hy::ExitController broken = with_velocities(good, u);
      ve::ControllerCertificate cert;
      const auto found = ve::check_exit_controller(t, broken, successor_of(t, broken), options, &cert);
      INFO(conditions_of(found));
      const auto invariance = with(found, Condition::Invariance);
      REQUIRE(invariance.size() == 1);
      CHECK(invariance[0]->vertex == i);
      CHECK(invariance[0]->edge == j);
      CHECK(invariance[0]->value == Approx(n_j.dot(u[i])).epsilon(1e-12));
      CHECK(invariance[0]->value > 0);
      CHECK(invariance[0]->bound == 0);
      CHECK(invariance[0]->triangle == q);
      CHECK(invariance[0]->exit_edge == e);
      CHECK_THAT(invariance[0]->message, Catch::Matchers::Contains("vertex " + std::to_string(i)) &&
                                             Catch::Matchers::Contains("edge " + std::to_string(j)));
      CHECK(found.size() == 1);  // nothing else is wrong
      CHECK_FALSE(cert.certified);
      CHECK(cert.invariance_margin == Approx(-n_j.dot(u[i])));

      // The numerical check finds it on its own: some run leaves by edge j (a wall or another
      // neighbour than the successor).
      const auto runs = ve::simulate_exit_controller(t, broken, quick_numerical());
      INFO(conditions_of(runs));
      const auto exits = with(runs, Condition::NumericalExit);
      REQUIRE_FALSE(exits.empty());
      CHECK(exits.size() == runs.size());
      CHECK(std::any_of(exits.begin(), exits.end(), [&](const ve::Violation* x) {
        return x->edge == j && x->message.find("left through edge " + std::to_string(j)) != std::string::npos;
      }));
    }
  }
}

TEST_CASE("velocities beyond u_max are input-bound violations at those vertices") {
  const ab::Triangulation& t = example1().t;
  const hy::ControllerOptions options;
  const auto [q, e] = some_exit(t, 3);
  const hy::ExitController good = hy::make_exit_controller(t, q, e, options);
  std::array<Point, 3> u = good.vertex_velocity;
  for (Point& x : u) x *= 1.5;
  const auto found = ve::check_exit_controller(t, with_velocities(good, u), successor_of(t, good), options);
  INFO(conditions_of(found));
  const auto input = with(found, Condition::InputBound);
  std::size_t expected = 0;
  for (int i = 0; i < 3; ++i) {
    if (u[i].norm() <= options.u_max) continue;
    ++expected;
    CHECK(std::any_of(input.begin(), input.end(), [&](const ve::Violation* x) {
      return x->vertex == i && x->value == Approx(u[i].norm()) && x->bound == options.u_max;
    }));
  }
  CHECK(expected > 0);
  CHECK(input.size() == expected);
  CHECK(found.size() == input.size());  // scaling keeps every sign
}

TEST_CASE("velocities along the exit edge are an exit-speed violation, not a flow one") {
  const ab::Triangulation& t = example1().t;
  const hy::ControllerOptions options;
  const auto [q, e] = some_exit(t, 5);
  const hy::ExitController good = hy::make_exit_controller(t, q, e, options);
  const auto v = vertices_of(t, q);
  const Point n_e = outward_normal(v, e);
  const Point along = Point(-n_e.y(), n_e.x());
  const std::array<Point, 3> u = {0.5 * along - 0.01 * n_e, 0.5 * along - 0.01 * n_e, 0.5 * along - 0.01 * n_e};
  ve::ControllerCertificate cert;
  const auto found = ve::check_exit_controller(t, with_velocities(good, u), successor_of(t, good), options, &cert);
  INFO(conditions_of(found));
  const auto speed = with(found, Condition::ExitSpeed);
  REQUIRE(speed.size() == 1);
  CHECK(speed[0]->value == Approx(-0.01));
  CHECK(speed[0]->edge == e);
  CHECK(with(found, Condition::Flow).empty());
  CHECK(cert.flow_margin == Approx(std::sqrt(0.25 + 0.0001)));  // ξ = u / |u|
  CHECK(std::isinf(cert.exit_time_bound));
}

TEST_CASE("velocities spread round the circle fail the flow condition with the exact margin") {
  const ab::Triangulation& t = example1().t;
  const hy::ControllerOptions options;
  const auto [q, e] = some_exit(t, 2);
  const hy::ExitController good = hy::make_exit_controller(t, q, e, options);
  std::array<Point, 3> u;
  for (int i = 0; i < 3; ++i) u[i] = 0.5 * Point(std::cos(2 * kPi * i / 3 + 0.3), std::sin(2 * kPi * i / 3 + 0.3));
  ve::ControllerCertificate cert;
  const auto found = ve::check_exit_controller(t, with_velocities(good, u), successor_of(t, good), options, &cert);
  INFO(conditions_of(found));
  const auto flow = with(found, Condition::Flow);
  REQUIRE(flow.size() == 1);
  // Three vectors 120° apart: the best ξ makes 60° with two of them, min ξ · u_i = −|u| / 2.
  CHECK(flow[0]->value == Approx(-0.25));
  CHECK(cert.flow_margin == Approx(-0.25));
  CHECK(with(found, Condition::ExitSpeed).size() == 1);  // one of them points inwards
  // All zero: no ξ does better than 0.
  const auto zero = ve::check_exit_controller(t, with_velocities(good, {Point::Zero(), Point::Zero(), Point::Zero()}),
                                              successor_of(t, good), options);
  CHECK(with(zero, Condition::Flow).size() == 1);
  CHECK(with(zero, Condition::ExitSpeed).size() == 1);
}

TEST_CASE("a wrong successor is a shared-edge violation") {
  const ab::Triangulation& t = example1().t;
  const hy::ControllerOptions options;
  const auto [q, e] = some_exit(t, 4);
  const hy::ExitController c = hy::make_exit_controller(t, q, e, options);
  const TriangleId right = successor_of(t, c);
  for (TriangleId wrong : {q, TriangleId(right.value() + 1)}) {
    const auto found = ve::check_exit_controller(t, c, wrong, options);
    INFO(conditions_of(found));
    REQUIRE(found.size() == 1);
    CHECK(found[0].condition == Condition::SharedEdge);
    CHECK(found[0].edge == e);
    CHECK(found[0].value == right.value());
    CHECK(found[0].bound == wrong.value());
  }
  // check_controllers refuses a use whose successor is not a neighbour, or a missing triangle.
  const World& world = example1();
  const std::vector<ve::ControllerUse> not_neighbour = {{q, q}};
  CHECK_THROWS_AS(ve::check_controllers(world.t, world.w, not_neighbour), std::invalid_argument);
  const std::vector<ve::ControllerUse> missing = {{TriangleId(static_cast<std::uint32_t>(world.t.num_triangles())), std::nullopt}};
  CHECK_THROWS_AS(ve::check_controllers(world.t, world.w, missing), std::invalid_argument);
}

TEST_CASE("a terminal controller with its gain sign flipped fails convergence and invariance") {
  const ab::Triangulation& t = example1().t;
  const hy::ControllerOptions options;
  const TriangleId q(11);
  const hy::TerminalController good = hy::make_terminal_controller(t, q, options);
  ve::ControllerCertificate good_cert;
  REQUIRE(ve::check_terminal_controller(t, good, options, &good_cert).empty());
  CHECK(good_cert.max_eigenvalue_real == Approx(-good.gain));
  REQUIRE(ve::simulate_terminal_controller(t, good, quick_numerical(), &good_cert).empty());
  const auto v = vertices_of(t, q);
  const double diameter = std::max({(v[1] - v[0]).norm(), (v[2] - v[1]).norm(), (v[0] - v[2]).norm()});
  CHECK(good_cert.numerical_worst <= 1e-7 * diameter);

  hy::TerminalController flipped = good;
  for (Point& u : flipped.vertex_velocity) u = -u;
  flipped.field.F = -flipped.field.F;
  flipped.field.g = -flipped.field.g;
  ve::ControllerCertificate cert;
  const auto found = ve::check_terminal_controller(t, flipped, options, &cert);
  INFO(conditions_of(found));
  const auto convergence = with(found, Condition::Convergence);
  REQUIRE(convergence.size() == 1);  // the equilibrium is still the centroid; F = +k I
  CHECK(convergence[0]->value == Approx(good.gain));
  CHECK(cert.max_eigenvalue_real == Approx(good.gain));
  // Every vertex now points out of both its edges: six inequalities, each n_j · u_i > 0.
  const auto invariance = with(found, Condition::Invariance);
  REQUIRE(invariance.size() == 6);
  for (const ve::Violation* x : invariance) {
    CHECK(*x->vertex != *x->edge);
    CHECK(x->value == Approx(outward_normal(v, *x->edge).dot(flipped.vertex_velocity[*x->vertex])));
    CHECK(x->value > 0);
  }
  const auto runs = ve::simulate_terminal_controller(t, flipped, quick_numerical());
  CHECK_FALSE(with(runs, Condition::NumericalTerminal).empty());
}

TEST_CASE("a field inconsistent with its vertex velocities is a geometry violation") {
  const ab::Triangulation& t = example1().t;
  const hy::ControllerOptions options;
  const auto [q, e] = some_exit(t, 9);
  const hy::ExitController good = hy::make_exit_controller(t, q, e, options);
  hy::ExitController shifted = good;
  shifted.field.g += Point(0.1, 0);
  auto found = ve::check_exit_controller(t, shifted, successor_of(t, good), options);
  INFO(conditions_of(found));
  auto geometry = with(found, Condition::Geometry);
  REQUIRE(geometry.size() == 3);  // wrong at every vertex
  for (const ve::Violation* x : geometry) CHECK(x->value == Approx(0.1));
  CHECK(found.size() == 3);

  hy::ExitController moved = good;
  moved.vertex[1] += Point(0.01, 0);
  found = ve::check_exit_controller(t, moved, successor_of(t, good), options);
  REQUIRE(with(found, Condition::Geometry).size() == 1);
  CHECK(with(found, Condition::Geometry)[0]->vertex == 1);

  hy::ExitController long_normal = good;
  long_normal.normal[2] *= 2;
  found = ve::check_exit_controller(t, long_normal, successor_of(t, good), options);
  REQUIRE(with(found, Condition::Geometry).size() == 1);
  CHECK(with(found, Condition::Geometry)[0]->edge == 2);

  hy::TerminalController terminal = hy::make_terminal_controller(t, q, options);
  terminal.field.F(0, 1) += 0.2;
  found = ve::check_terminal_controller(t, terminal, options);
  CHECK_FALSE(with(found, Condition::Geometry).empty());
}

// ---- random triangles ----

/// A triangle with angles α at v0 and β at v1 (CCW), scaled, rotated and moved; with its three
/// "anticomplementary" neighbours (v_{i+1} + v_{i+2} − v_i), which tile the triangle twice as
/// large and give every edge a neighbour.
ab::Triangulation four_triangles(const std::array<Point, 3>& v) {
  std::vector<Point> points(v.begin(), v.end());
  std::vector<ab::Triangle> triangles(4);
  triangles[0].vertex = {0, 1, 2};
  for (int i = 0; i < 3; ++i) {
    points.push_back(v[(i + 1) % 3] + v[(i + 2) % 3] - v[i]);
    ab::Triangle& n = triangles[static_cast<std::size_t>(i + 1)];
    n.vertex = {static_cast<std::uint32_t>(3 + i), static_cast<std::uint32_t>((i + 2) % 3),
                static_cast<std::uint32_t>((i + 1) % 3)};
    n.neighbour[0] = TriangleId(0);
    n.edge_kind = {ab::EdgeKind::Interior, ab::EdgeKind::Boundary, ab::EdgeKind::Boundary};
    triangles[0].neighbour[i] = TriangleId(static_cast<std::uint32_t>(i + 1));
    triangles[0].edge_kind[i] = ab::EdgeKind::Interior;
  }
  return ab::Triangulation(points, triangles, {}, {{}}, true);
}

TEST_CASE("random triangles: make_exit_controller is certified both ways with an optimal witness") {
  tlmp::test::check_property("exit and terminal controllers of random triangles", 40, [] {
    const double min_angle = 15;
    const double alpha = *rc::gen::inRange(0, 1000) / 1000.0 * (180 - 3 * min_angle) + min_angle;
    const double beta_max = 180 - min_angle - alpha;
    RC_PRE(beta_max >= min_angle);
    const double beta = min_angle + *rc::gen::inRange(0, 1000) / 1000.0 * (beta_max - min_angle);
    const double gamma = 180 - alpha - beta;
    const double side = std::pow(10.0, *rc::gen::inRange(-200, 200) / 100.0);
    const double theta = *rc::gen::inRange(0, 3600) / 3600.0 * 2 * kPi;
    const Point origin(*rc::gen::inRange(-1000, 1000) / 10.0, *rc::gen::inRange(-1000, 1000) / 10.0);
    const double a = alpha * kPi / 180, b = beta * kPi / 180, g = gamma * kPi / 180;
    const double second = side * std::sin(b) / std::sin(g);  // law of sines: |v0 v2|
    const std::array<Point, 3> v = {origin, origin + side * Point(std::cos(theta), std::sin(theta)),
                                    origin + second * Point(std::cos(theta + a), std::sin(theta + a))};
    const ab::Triangulation t = four_triangles(v);
    const int e = *rc::gen::inRange(0, 3);
    hy::ControllerOptions options;
    options.u_max = std::pow(10.0, *rc::gen::inRange(-100, 100) / 100.0);
    const TriangleId q(0);
    const hy::ExitController c = hy::make_exit_controller(t, q, e, options);
    ve::CertificateOptions numerical = quick_numerical();
    numerical.controllers = options;
    numerical.seed = *rc::gen::arbitrary<std::uint64_t>();
    ve::ControllerCertificate cert;
    const auto algebraic = ve::check_exit_controller(t, c, TriangleId(static_cast<std::uint32_t>(e + 1)), options, &cert);
    RC_ASSERT(algebraic.empty());
    const auto runs = ve::simulate_exit_controller(t, c, numerical, &cert);
    RC_LOG() << conditions_of(runs);
    RC_ASSERT(runs.empty());
    RC_ASSERT(cert.certified);
    RC_ASSERT(cert.numerical_runs == std::size_t{3 + 2 * 2 + 3});
    // ξ optimal: at least the exit normal's value δ, unit, attaining its margin, and no worse
    // than the best of 2880 directions; min_i ξ · u_i is max|u_i|-Lipschitz in the angle of ξ,
    // so that best is within max|u_i| Δθ / 2 of the optimum.
    RC_ASSERT(cert.flow_margin >= cert.exit_speed - 1e-12 * options.u_max);
    RC_ASSERT(std::abs(cert.flow_witness.norm() - 1) < 1e-12);
    const auto& u = c.vertex_velocity;
    const auto min_dot = [&](const Point& xi) { return std::min({xi.dot(u[0]), xi.dot(u[1]), xi.dot(u[2])}); };
    RC_ASSERT(std::abs(min_dot(cert.flow_witness) - cert.flow_margin) < 1e-12 * options.u_max);
    double sampled = -1e300;
    const int directions = 2880;
    for (int k = 0; k < directions; ++k) {
      const double phi = 2 * kPi * k / directions;
      sampled = std::max(sampled, min_dot(Point(std::cos(phi), std::sin(phi))));
    }
    const double step = 2 * kPi / directions;
    RC_ASSERT(cert.flow_margin >= sampled - 1e-12 * options.u_max);
    const double fastest = std::max({u[0].norm(), u[1].norm(), u[2].norm()});
    RC_ASSERT(cert.flow_margin <= sampled + fastest * step / 2 + 1e-12 * options.u_max);
    // The exit-time bound from the test's own height, and the runs within it.
    const double h0 = outward_normal(v, e).dot(v[(e + 1) % 3] - v[e]);
    RC_ASSERT(std::abs(cert.exit_time_bound - h0 / cert.exit_speed) <= 1e-9 * cert.exit_time_bound);
    RC_ASSERT(cert.numerical_worst <= cert.exit_time_bound * (1 + 1e-6));

    const hy::TerminalController terminal = hy::make_terminal_controller(t, q, options);
    ve::ControllerCertificate tc;
    RC_ASSERT(ve::check_terminal_controller(t, terminal, options, &tc).empty());
    RC_ASSERT(ve::simulate_terminal_controller(t, terminal, numerical, &tc).empty());
    RC_ASSERT(tc.certified);
    RC_ASSERT(std::abs(tc.equilibrium_barycentric_min - 1.0 / 3) < 1e-9);
  });
}

// ---- plan_controllers ----

pl::PlanStep step(const ab::Triangulation& t, TriangleId q, std::optional<Point> point = std::nullopt) {
  return {q, tlmp::automata::StateId(0), point.value_or(t.triangle(q).centroid)};
}

Point shared_midpoint(const ab::Triangulation& t, TriangleId a, TriangleId b) {
  const int k = *hy::shared_edge(t, a, b);
  const auto v = vertices_of(t, a);
  return (v[(k + 1) % 3] + v[(k + 2) % 3]) / 2;
}

TEST_CASE("plan_controllers lists a plan's controllers in order of use, U-turn phases included") {
  const ab::Triangulation& t = example1().t;
  const auto [a, e] = some_exit(t, 6);
  const TriangleId b = *t.triangle(a).neighbour[e];
  using Use = ve::ControllerUse;

  pl::Plan halting;
  halting.satisfiable = true;
  halting.halts = true;
  halting.prefix = {step(t, a), step(t, b, shared_midpoint(t, a, b)), step(t, a, shared_midpoint(t, a, b))};
  halting.cycle = {step(t, a)};
  // b is entered by the edge it leaves by: the terminal controller first (run_open_loop's
  // U-turn entry phase); a is the goal.
  CHECK(ve::plan_controllers(t, halting) ==
        std::vector<Use>{{a, b}, {b, std::nullopt}, {b, a}, {a, std::nullopt}});

  // Starting on the exit edge is a U-turn too.
  pl::Plan from_edge = halting;
  from_edge.prefix = {step(t, a, shared_midpoint(t, a, b)), step(t, b, shared_midpoint(t, a, b))};
  from_edge.cycle = {step(t, b)};
  CHECK(ve::plan_controllers(t, from_edge) == std::vector<Use>{{a, std::nullopt}, {a, b}, {b, std::nullopt}});

  // A recurrence a, b, a, b, …: after the first step every step is a U-turn.
  pl::Plan cycle;
  cycle.satisfiable = true;
  cycle.cycle = {step(t, a), step(t, b, shared_midpoint(t, a, b))};
  CHECK(ve::plan_controllers(t, cycle) == std::vector<Use>{{a, b}, {b, std::nullopt}, {b, a}, {a, std::nullopt}});

  // A halting plan whose prefix is empty: the goal only.
  pl::Plan stay;
  stay.satisfiable = true;
  stay.halts = true;
  stay.cycle = {step(t, a)};
  CHECK(ve::plan_controllers(t, stay) == std::vector<Use>{{a, std::nullopt}});

  CHECK(ve::plan_controllers(t, pl::Plan{}).empty());
  pl::Plan broken = halting;
  broken.prefix = {step(t, a), step(t, a)};
  CHECK_THROWS_AS(ve::plan_controllers(t, broken), std::invalid_argument);
}

TEST_CASE("the paper's task on example1: the plan's controllers, all certified") {
  const World& world = example1();
  const auto phi = tlmp::logic::parse_formula_or_throw("F area1 & F area2 & F area3 & F area4");
  const auto buchi = tlmp::automata::translate(phi, pl::translate_options_for(world.t, phi));
  const pl::Planner planner(world.t, buchi, *world.w.initial);
  const pl::Plan& plan = planner.plan();
  REQUIRE(plan.satisfiable);
  const auto uses = ve::plan_controllers(world.t, plan);
  // Oracle: each consecutive pair of the halting plan's steps is one exit controller, the goal
  // one terminal controller; U-turn phases add terminal controllers of visited triangles only.
  std::vector<ve::ControllerUse> exits;
  for (std::size_t k = 0; k + 1 < plan.prefix.size(); ++k) {
    const ve::ControllerUse use{plan.prefix[k].triangle, plan.prefix[k + 1].triangle};
    if (std::find(exits.begin(), exits.end(), use) == exits.end()) exits.push_back(use);
  }
  std::vector<ve::ControllerUse> listed_exits;
  for (const auto& use : uses) {
    if (use.successor) listed_exits.push_back(use);
    else CHECK(std::any_of(plan.prefix.begin(), plan.prefix.end(),
                           [&](const pl::PlanStep& s) { return s.triangle == use.triangle; }));
  }
  CHECK(listed_exits == exits);
  REQUIRE(plan.halts);
  CHECK(std::find(uses.begin(), uses.end(), ve::ControllerUse{plan.prefix.back().triangle, std::nullopt}) != uses.end());
  CHECK(uses.size() < ve::all_controllers(world.t).size());
  const auto report = ve::check_controllers(world.t, world.w, uses, quick_numerical());
  INFO(ve::report_text(report));
  CHECK(report.ok());
  CHECK(report.certificates.size() == uses.size());
}

// ---- observation preservation, reports ----

TEST_CASE("a hand-made triangulation that is not observation preserving is reported") {
  // The square [0,2]² split along its diagonal, region a its left half: neither triangle lies
  // in one label set. Both claim a; triangle 0 (below the diagonal) has the corner (2, 0)
  // outside it.
  ab::Workspace input;
  input.boundary = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  ab::Region a;
  a.name = "a";
  a.polygon = {{0, 0}, {1, 0}, {1, 2}, {0, 2}};
  input.regions = {a};
  const ab::Workspace w = ab::make_workspace(input);
  std::vector<ab::Triangle> triangles(2);
  triangles[0].vertex = {0, 1, 2};
  triangles[1].vertex = {0, 2, 3};
  triangles[0].neighbour[1] = TriangleId(1);
  triangles[1].neighbour[2] = TriangleId(0);
  triangles[0].edge_kind = {ab::EdgeKind::Boundary, ab::EdgeKind::Interior, ab::EdgeKind::Boundary};
  triangles[1].edge_kind = {ab::EdgeKind::Boundary, ab::EdgeKind::Boundary, ab::EdgeKind::Interior};
  triangles[0].label = triangles[1].label = 1;
  const ab::Triangulation t({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, triangles, {"a"}, {{}, {0}}, true);
  const auto uses = ve::all_controllers(t);
  CHECK(uses.size() == 4);  // one exit controller each way, two terminal controllers
  const auto report = ve::check_controllers(t, w, uses, quick_numerical());
  CHECK_FALSE(report.observation_preserving);
  CHECK_FALSE(report.ok());
  const auto observation = with(report.violations, Condition::ObservationPreserving);
  REQUIRE(observation.size() == 1);
  CHECK(observation[0]->triangle == TriangleId(0));
  CHECK_THAT(observation[0]->message, Catch::Matchers::Contains("triangle 0"));
  CHECK(report.violations.size() == 1);  // the controllers themselves are fine
  // The same triangles labelled truthfully for a region that is the lower-right triangle.
  ab::Workspace input2 = input;
  input2.regions[0].polygon = {{0, 0}, {2, 0}, {2, 2}};
  const ab::Workspace w2 = ab::make_workspace(input2);
  std::vector<ab::Triangle> truthful = triangles;
  truthful[1].label = 0;
  const ab::Triangulation t2({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, truthful, {"a"}, {{}, {0}}, true);
  CHECK(ve::check_controllers(t2, w2, uses, quick_numerical()).ok());
}

TEST_CASE("the reports list every violation with its inequality and value") {
  const World& world = example1();
  ve::CertificateOptions options = quick_numerical();
  options.numerical = false;
  const std::vector<ve::ControllerUse> uses = {ve::all_controllers(world.t).front(), {TriangleId(0), std::nullopt}};
  const auto good = ve::check_controllers(world.t, world.w, uses, options);
  REQUIRE(good.ok());
  const nlohmann::json j = nlohmann::json::parse(ve::report_json(good, true));
  CHECK(j["certified"] == true);
  CHECK(j["controllers"] == 2);
  CHECK(j["exit_controllers"] == 1);
  CHECK(j["terminal_controllers"] == 1);
  CHECK(j["numerical_runs"] == 0);
  CHECK(j["observation_preserving"] == true);
  CHECK(j["violations"].empty());
  REQUIRE(j["certificates"].size() == 2);
  CHECK(j["certificates"][0]["exit_speed"].get<double>() == good.certificates[0].exit_speed);
  CHECK(j["certificates"][0]["flow_witness"].size() == 2);
  CHECK(j["certificates"][1]["terminal"] == true);
  CHECK(j["min_exit_speed"].get<double>() == good.min_exit_speed);
  CHECK_FALSE(nlohmann::json::parse(ve::report_json(good)).contains("certificates"));

  ve::CertificateReport bad = good;
  ve::Violation v;
  v.triangle = TriangleId(4);
  v.exit_edge = 1;
  v.condition = Condition::Invariance;
  v.vertex = 0;
  v.edge = 2;
  v.value = 0.25;
  v.message = "triangle 4, exit edge 1: invariance fails at vertex 0 on edge 2";
  bad.violations.push_back(v);
  const nlohmann::json jb = nlohmann::json::parse(ve::report_json(bad));
  CHECK(jb["certified"] == false);
  REQUIRE(jb["violations"].size() == 1);
  CHECK(jb["violations"][0]["condition"] == "invariance");
  CHECK(jb["violations"][0]["triangle"] == 4);
  CHECK(jb["violations"][0]["exit_edge"] == 1);
  CHECK(jb["violations"][0]["vertex"] == 0);
  CHECK(jb["violations"][0]["edge"] == 2);
  CHECK(jb["violations"][0]["value"] == 0.25);
  CHECK(jb["violations"][0]["bound"] == 0);
  const std::string text = ve::report_text(bad);
  CHECK_THAT(text, Catch::Matchers::Contains("[invariance] triangle 4, exit edge 1"));
  CHECK_THAT(text, Catch::Matchers::Contains("1 violation"));
  CHECK_THAT(ve::report_text(good), Catch::Matchers::Contains("certified"));
  for (Condition c : {Condition::Geometry, Condition::SharedEdge, Condition::Invariance, Condition::Flow,
                      Condition::ExitSpeed, Condition::InputBound, Condition::Convergence,
                      Condition::NumericalExit, Condition::NumericalTerminal,
                      Condition::ObservationPreserving}) {
    CHECK_FALSE(ve::condition_name(c).empty());
  }
  CHECK(ve::condition_name(Condition::ObservationPreserving) == "observation-preserving");
  CHECK(ve::condition_name(Condition::NumericalExit) == "numerical-exit");
}

TEST_CASE("bad certificate options are rejected with a message") {
  const World& world = example1();
  ve::CertificateOptions options;
  options.tolerance = 0;
  CHECK_THROWS_WITH(ve::check_controllers(world.t, world.w, ve::all_controllers(world.t), options),
                    Catch::Matchers::Contains("tolerance"));
}

}  // namespace
