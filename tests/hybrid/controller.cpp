// Triangle controllers (docs/hybrid.md "Controllers"), each property against an oracle of
// the test's own: outward normals, barycentric coordinates and angles computed here; the
// vertex programs' optima by dense sampling of their feasible sets and by a closed form derived
// from the angles (docs/hybrid.md); trajectories by the exact flow exp(A t) of the affine
// field (Eigen's matrix exponential), not by the simulator.
#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "support/property.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/hybrid/controller.hpp"

namespace {

namespace ab = tlmp::abstraction;
using tlmp::hybrid::ControllerError;
using tlmp::hybrid::ControllerOptions;
using tlmp::hybrid::ExitController;
using tlmp::hybrid::TerminalController;
using ab::Point;
using ab::TriangleId;
using Vertices = std::array<Point, 3>;

constexpr double kPi = std::numbers::pi;
const TriangleId kQ{0};

// ---- the test's own geometry ----

/// A triangulation of one counter-clockwise triangle; each open edge leads back to the triangle
/// itself (all an exit controller asks of the exit edge is a neighbour), the others are walls.
ab::Triangulation one_triangle(const Vertices& v, std::array<bool, 3> open = {true, true, true}) {
  ab::Triangle triangle;
  triangle.vertex = {0, 1, 2};
  for (int i = 0; i < 3; ++i) {
    if (open[i]) triangle.neighbour[i] = kQ;
    triangle.edge_kind[i] = open[i] ? ab::EdgeKind::Interior : ab::EdgeKind::Boundary;
  }
  return ab::Triangulation({v[0], v[1], v[2]}, {triangle}, {}, {{}}, true);
}

/// The unit normal of the edge opposite v[j], oriented away from v[j] (no orientation assumed).
Point outward_normal(const Vertices& v, int j) {
  const Point a = v[(j + 1) % 3];
  const Point d = v[(j + 2) % 3] - a;
  Point n = Point(-d.y(), d.x()).normalized();
  return n.dot(v[j] - a) > 0 ? Point(-n) : n;
}

/// Interior angle at v[i].
double angle(const Vertices& v, int i) {
  const Point a = v[(i + 1) % 3] - v[i];
  const Point b = v[(i + 2) % 3] - v[i];
  return std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b));
}

/// Distance from v[i] to the line of the opposite edge.
double height(const Vertices& v, int i) {
  return outward_normal(v, i).dot(v[(i + 1) % 3] - v[i]);
}

// ---- oracles for the vertex programs ----

/// n · u ≤ bound.
struct Cut {
  Point n;
  double bound = 0;
};

/// The program of vertex i for exit edge e, from the conditions of docs/hybrid.md: invariance with margin
/// on every non-exit edge through v_i.
std::vector<Cut> vertex_cuts(const Vertices& v, int e, int i, double margin, double u_max) {
  std::vector<Cut> cuts;
  for (int j = 0; j < 3; ++j) {
    const bool through_vertex = j != i;  // edge j holds every vertex but v_j
    if (j != e && through_vertex) cuts.push_back({outward_normal(v, j), -margin * u_max});
  }
  return cuts;
}

/// The best objective · u found by sampling the feasible set {|u| ≤ u_max} ∩ cuts densely: the
/// circle, each cut's line across the disc, and along each of n rays the two ends of the
/// feasible radii (the objective is linear along a ray). Nothing if no sample is feasible.
/// Plain doubles: this runs some 10^8 times per test run in Debug builds.
std::optional<double> sampled_optimum(const Point& objective, const std::vector<Cut>& cut_list,
                                      double u_max, int n) {
  struct Line {
    double nx, ny, bound;
  };
  std::array<Line, 3> cuts{};
  const std::size_t count = cut_list.size();
  for (std::size_t c = 0; c < count; ++c) {
    cuts[c] = {cut_list[c].n.x(), cut_list[c].n.y(), cut_list[c].bound};
  }
  const double ox = objective.x(), oy = objective.y();
  const double tolerance = 1e-13 * u_max;
  const double radius2 = (u_max + tolerance) * (u_max + tolerance);
  double best = -std::numeric_limits<double>::infinity();
  bool found = false;
  const auto consider = [&](double ux, double uy) {
    if (ux * ux + uy * uy > radius2) return;
    for (std::size_t c = 0; c < count; ++c) {
      if (cuts[c].nx * ux + cuts[c].ny * uy > cuts[c].bound + tolerance) return;
    }
    const double value = ox * ux + oy * uy;
    if (value > best) best = value;
    found = true;
  };
  for (int k = 0; k < n; ++k) {
    const double theta = 2 * kPi * k / n;
    const double dx = std::cos(theta), dy = std::sin(theta);
    consider(u_max * dx, u_max * dy);
    double lo = 0, hi = u_max;
    for (std::size_t c = 0; c < count; ++c) {
      const double nd = cuts[c].nx * dx + cuts[c].ny * dy;
      if (nd > 0) hi = std::min(hi, cuts[c].bound / nd);
      if (nd < 0) lo = std::max(lo, cuts[c].bound / nd);
      if (nd == 0 && cuts[c].bound < 0) hi = -1;
    }
    if (lo <= hi) {
      consider(lo * dx, lo * dy);
      consider(hi * dx, hi * dy);
    }
  }
  for (std::size_t c = 0; c < count; ++c) {
    const double fx = cuts[c].bound * cuts[c].nx, fy = cuts[c].bound * cuts[c].ny;
    for (int k = 0; k <= n; ++k) {
      const double t = -u_max + 2 * u_max * k / n;
      consider(fx - t * cuts[c].ny, fy + t * cuts[c].nx);
    }
  }
  if (!found) return std::nullopt;
  return best;
}

/// How far below the true optimum the sampled one may be: samples are at most 2π u_max / n
/// apart along the feasible set's boundary, made of at most five arcs and segments.
double sampling_tolerance(double u_max, int n) { return 6 * 2 * kPi * u_max / n; }

/// The closed form of docs/hybrid.md: the optimal exit speed at a vertex v_i of the exit edge
/// (interior angle α_i) is u_max f(α_i), f(α) = 1 if α ≤ acos m, else cos(α − acos m); at the
/// opposite vertex it is the smaller of the two, provided sin(α_e / 2) ≥ m.
double closed_form_speed(double alpha, double margin) {
  const double a = std::acos(margin);
  return alpha <= a ? 1.0 : std::cos(alpha - a);
}

// ---- random inputs ----

double uniform(double lo, double hi) {
  const int k = *rc::gen::inRange(0, 1'000'001);
  return lo + (hi - lo) * k / 1e6;
}

double log_uniform(double lo, double hi) { return lo * std::pow(hi / lo, uniform(0, 1)); }

/// A counter-clockwise triangle with every angle at least 1°, obtuse and needle-like ones
/// included, rotated, scaled, translated and with its vertices cyclically renumbered.
Vertices random_triangle(double max_scale, double max_offset) {
  const int shape = *rc::gen::inRange(0, 4);
  const double alpha = shape == 0 ? uniform(1, 3) : shape == 1 ? uniform(150, 178) : uniform(1, 178);
  const double beta = uniform(1, 179 - alpha);
  const double gamma = 180 - alpha - beta;
  const double deg = kPi / 180;
  // Law of sines: side AB opposite the angle γ at C, side AC opposite β at B.
  Vertices p = {Point(0, 0), Point(std::sin(gamma * deg), 0),
                std::sin(beta * deg) * Point(std::cos(alpha * deg), std::sin(alpha * deg))};
  const double theta = uniform(0, 2 * kPi);
  Eigen::Matrix2d rotation;
  rotation << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  const double scale = log_uniform(0.1, max_scale);
  const Point offset(uniform(-max_offset, max_offset), uniform(-max_offset, max_offset));
  const int shift = *rc::gen::inRange(0, 3);
  Vertices v;
  for (int i = 0; i < 3; ++i) v[i] = offset + scale * (rotation * p[(i + shift) % 3]);
  return v;
}

double random_margin() {
  switch (*rc::gen::inRange(0, 3)) {
    case 0: return 0;
    case 1: return uniform(0, 0.3);
    default: return uniform(0, 0.95);
  }
}

/// A point of the closed triangle from barycentric weights.
Point random_point_in(const Vertices& v) {
  const double w0 = uniform(0.001, 1), w1 = uniform(0.001, 1), w2 = uniform(0.001, 1);
  return (w0 * v[0] + w1 * v[1] + w2 * v[2]) / (w0 + w1 + w2);
}

// ---- the exact flow of an affine field ----

/// exp(A dt) for A = [F g; 0 0]: one exact step of x' = F x + g in homogeneous coordinates,
/// kept as plain doubles (the stepping loops run ~10^6 times in Debug builds).
struct FlowStep {
  double a, b, c, d, gx, gy;
  Point operator()(const Point& x) const {
    return Point(a * x.x() + b * x.y() + gx, c * x.x() + d * x.y() + gy);
  }
};

FlowStep flow_step(const tlmp::hybrid::AffineField& field, double dt) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  a.topLeftCorner<2, 2>() = field.F;
  a.topRightCorner<2, 1>() = field.g;
  const Eigen::Matrix3d e = (a * dt).exp();
  return {e(0, 0), e(0, 1), e(1, 0), e(1, 1), e(0, 2), e(1, 2)};
}

/// The barycentric coordinates of a triangle as three affine functions, from the oracle's
/// normals, evaluated in plain doubles.
struct Barycentric {
  std::array<double, 3> nx{}, ny{}, offset{}, scale{};
  explicit Barycentric(const Vertices& v) {
    for (int j = 0; j < 3; ++j) {
      const Point n = outward_normal(v, j);
      const Point a = v[(j + 1) % 3];
      nx[j] = n.x();
      ny[j] = n.y();
      offset[j] = n.dot(a);
      scale[j] = 1 / n.dot(a - v[j]);
    }
  }
  double operator()(int j, const Point& x) const {
    return (offset[j] - nx[j] * x.x() - ny[j] * x.y()) * scale[j];
  }
  std::array<double, 3> operator()(const Point& x) const {
    return {(*this)(0, x), (*this)(1, x), (*this)(2, x)};
  }
};

/// What a trajectory does before it leaves the triangle.
struct ExitOracle {
  bool left = false;           ///< it left within the horizon
  double time = 0;             ///< when it crossed the exit edge's line
  double worst_other = 1;      ///< the smallest non-exit coordinate until then, crossing included
};

/// Follows the exact flow from x0 for n steps of dt and reports the first crossing of the line
/// of edge e (barycentric coordinate e reaching 0), interpolated within the step.
ExitOracle follow_to_exit(const Vertices& v, const tlmp::hybrid::AffineField& field, int e,
                          const Point& x0, double dt, int n) {
  const FlowStep step = flow_step(field, dt);
  const Barycentric barycentric(v);
  ExitOracle result;
  Point x = x0;
  std::array<double, 3> lambda = barycentric(x);
  for (int k = 1; k <= n; ++k) {
    for (int j = 0; j < 3; ++j) {
      if (j != e) result.worst_other = std::min(result.worst_other, lambda[j]);
    }
    const Point next = step(x);
    const std::array<double, 3> next_lambda = barycentric(next);
    if (next_lambda[e] < 0) {
      const double s = std::max(0.0, lambda[e]) / (std::max(0.0, lambda[e]) - next_lambda[e]);
      const Point crossing = x + s * (next - x);
      for (int j = 0; j < 3; ++j) {
        if (j != e) result.worst_other = std::min(result.worst_other, barycentric(j, crossing));
      }
      result.left = true;
      result.time = (k - 1 + s) * dt;
      return result;
    }
    x = next;
    lambda = next_lambda;
  }
  return result;
}

// ---- the certificate, checked from scratch ----

/// The conditions of docs/hybrid.md at the vertices, with the reported margins, against the test's
/// own geometry; and the field against the vertex velocities.
void check_exit_certificate(const Vertices& v, int e, const ControllerOptions& o,
                            const ExitController& c) {
  const double u_max = o.u_max;
  RC_ASSERT(c.exit_edge == e);
  RC_ASSERT(c.exit_speed > 0);
  RC_ASSERT(c.invariance_margin >= o.invariance_margin * u_max);
  RC_ASSERT(c.input_margin >= -1e-12);
  const Point n_exit = outward_normal(v, e);
  double min_speed = std::numeric_limits<double>::infinity();
  double min_clearance = std::numeric_limits<double>::infinity();
  double max_norm = 0;
  for (int i = 0; i < 3; ++i) {
    RC_ASSERT(c.vertex[i] == v[i]);
    RC_ASSERT((c.normal[i] - outward_normal(v, i)).norm() <= 1e-12);
    const Point& u = c.vertex_velocity[i];
    RC_ASSERT(u.norm() <= u_max + 1e-12);                            // input bound
    RC_ASSERT(n_exit.dot(u) >= c.exit_speed - 1e-12 * u_max);        // flow
    for (const Cut& cut : vertex_cuts(v, e, i, o.invariance_margin, u_max)) {
      RC_ASSERT(-cut.n.dot(u) >= c.invariance_margin - 1e-12 * u_max);  // invariance
      min_clearance = std::min(min_clearance, -cut.n.dot(u));
    }
    min_speed = std::min(min_speed, n_exit.dot(u));
    max_norm = std::max(max_norm, u.norm());
    // The field reproduces the vertex velocities (up to the cancellation in F x + g).
    const double scale = c.field.F.norm() * v[i].norm() + c.field.g.norm() + u_max;
    RC_ASSERT((c.field(v[i]) - u).norm() <= 1e-12 * scale);
  }
  RC_ASSERT(std::abs(c.exit_speed - min_speed) <= 1e-12 * u_max);
  RC_ASSERT(std::abs(c.invariance_margin - min_clearance) <= 1e-12 * u_max);
  RC_ASSERT(std::abs(c.input_margin - (u_max - max_norm)) <= 1e-12 * u_max);
  const double coordinates = std::max({v[0].norm(), v[1].norm(), v[2].norm()});
  RC_ASSERT(std::abs(c.height - height(v, e)) <= 1e-12 * coordinates);
  RC_ASSERT(std::abs(c.exit_time_bound() - height(v, e) / min_speed) <=
            1e-9 * c.exit_time_bound());
  // Barycentric interpolation: the field at the centroid is the mean velocity.
  const Point mean = (c.vertex_velocity[0] + c.vertex_velocity[1] + c.vertex_velocity[2]) / 3;
  const double scale = c.field.F.norm() * v[0].norm() + c.field.g.norm() + u_max;
  RC_ASSERT((c.field((v[0] + v[1] + v[2]) / 3) - mean).norm() <= 1e-12 * scale);
}

/// Exact margins: these tests judge the vertex programs at the requested margin.
ControllerOptions options(double u_max, double margin) {
  ControllerOptions o;
  o.u_max = u_max;
  o.invariance_margin = margin;
  o.relax_margin = false;
  return o;
}

}  // namespace

TEST_CASE("exit controllers on random triangles meet the conditions and are optimal") {
  tlmp::test::check_property("random triangles, exit edges, margins and bounds", 1000, [] {
    const Vertices v = random_triangle(100, 100);
    const ab::Triangulation t = one_triangle(v);
    const ControllerOptions o = options(log_uniform(0.1, 10), random_margin());
    const double m = o.invariance_margin;
    const double u_max = o.u_max;
    constexpr int kSamples = 2000;
    for (int e = 0; e < 3; ++e) {
      // Existence by the closed form (docs/hybrid.md), away from its thresholds.
      const double half_apex = std::sin(angle(v, e) / 2) - m;
      const double f1 = closed_form_speed(angle(v, (e + 1) % 3), m);
      const double f2 = closed_form_speed(angle(v, (e + 2) % 3), m);
      const bool clear = std::abs(half_apex) > 1e-9 && std::abs(f1) > 1e-9 && std::abs(f2) > 1e-9;
      const bool exists = half_apex > 0 && f1 > 0 && f2 > 0;
      std::optional<ExitController> c;
      try {
        c = tlmp::hybrid::make_exit_controller(t, kQ, e, o);
      } catch (const ControllerError&) {
        RC_ASSERT(m > 0);  // with margin 0 every triangle has one
        RC_ASSERT(!(clear && exists));
        // Some vertex program has no sampled point with positive exit speed.
        bool some_vertex_hopeless = false;
        for (int i = 0; i < 3; ++i) {
          const auto best = sampled_optimum(outward_normal(v, e), vertex_cuts(v, e, i, m, u_max),
                                            u_max, kSamples);
          some_vertex_hopeless = some_vertex_hopeless || !best || *best <= 1e-9 * u_max;
        }
        RC_ASSERT(some_vertex_hopeless);
        continue;
      }
      RC_ASSERT(!(clear && !exists));
      check_exit_certificate(v, e, o, *c);
      const Point n_exit = outward_normal(v, e);
      for (int i = 0; i < 3; ++i) {
        const double speed = n_exit.dot(c->vertex_velocity[i]);
        const auto best =
            sampled_optimum(n_exit, vertex_cuts(v, e, i, m, u_max), u_max, kSamples);
        if (best) {
          RC_ASSERT(*best <= speed + 1e-9 * u_max);
          RC_ASSERT(*best >= speed - sampling_tolerance(u_max, kSamples));
        }
        const double expected = i == e ? std::min(f1, f2) : closed_form_speed(angle(v, i), m);
        RC_ASSERT(std::abs(speed - u_max * expected) <= 1e-9 * u_max);
      }
    }
  });
}

TEST_CASE("the vertex programs match a fine sampling on chosen shapes") {
  // Right, equilateral, needle (1°), obtuse (170°, 178°) triangles; all exit edges; margins up
  // to what each shape allows. 20 000 samples per program.
  constexpr int kSamples = 20'000;
  const double deg = kPi / 180;
  const std::vector<Vertices> shapes = {
      {Point(0, 0), Point(1, 0), Point(0, 1)},
      {Point(0, 0), Point(1, 0), Point(0.5, std::sqrt(3.0) / 2)},
      {Point(0, 0), Point(1, 0), Point(std::cos(deg), std::sin(deg))},
      {Point(0, 0), Point(2, 0), Point(1, std::tan(5 * deg))},
      {Point(0, 0), Point(2, 0), Point(1, std::tan(1 * deg))},
      {Point(0, 0), Point(1, 0), Point(-1, 1)},
  };
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Vertices& v = shapes[s];
    const ab::Triangulation t = one_triangle(v);
    for (double m : {0.0, 0.004, 0.05, 0.3, 0.6}) {
      for (int e = 0; e < 3; ++e) {
        INFO("shape " << s << ", margin " << m << ", exit edge " << e);
        std::optional<ExitController> c;
        try {
          c = tlmp::hybrid::make_exit_controller(t, kQ, e, options(1, m));
        } catch (const ControllerError&) {
          CHECK(m > 0);
          continue;
        }
        for (int i = 0; i < 3; ++i) {
          const Point n_exit = outward_normal(v, e);
          const double speed = n_exit.dot(c->vertex_velocity[i]);
          const auto best = sampled_optimum(n_exit, vertex_cuts(v, e, i, m, 1), 1, kSamples);
          REQUIRE(best);
          CHECK(*best <= speed + 1e-9);
          CHECK(*best >= speed - sampling_tolerance(1, kSamples));
        }
      }
    }
  }
}

TEST_CASE("trajectories of the exact flow leave through the exit edge within the bound") {
  tlmp::test::check_property("random triangles, starts at vertices, edges and inside", 150, [] {
    const Vertices v = random_triangle(10, 10);
    const ab::Triangulation t = one_triangle(v);
    const ControllerOptions o = options(log_uniform(0.1, 10), uniform(0, 1) < 0.4 ? 0 : uniform(0, 0.2));
    for (int e = 0; e < 3; ++e) {
      std::optional<ExitController> c;
      try {
        c = tlmp::hybrid::make_exit_controller(t, kQ, e, o);
      } catch (const ControllerError&) {
        RC_ASSERT(o.invariance_margin > 0);
        continue;
      }
      std::vector<Point> starts(v.begin(), v.end());
      for (int j = 0; j < 3; ++j) {
        const double s = uniform(0.001, 0.999);
        starts.push_back(v[(j + 1) % 3] + s * (v[(j + 2) % 3] - v[(j + 1) % 3]));
        starts.push_back((v[(j + 1) % 3] + v[(j + 2) % 3]) / 2);
      }
      for (int k = 0; k < 4; ++k) starts.push_back(random_point_in(v));
      constexpr int kSteps = 400;
      const double bound = c->exit_time_bound();
      for (const Point& x0 : starts) {
        const ExitOracle r = follow_to_exit(v, c->field, e, x0, 1.02 * bound / kSteps, kSteps);
        RC_ASSERT(r.left);
        // The crossing time is interpolated linearly within a step of ~bound/400, hence the
        // relative slack; a trajectory of the exact flow cannot be slower than the bound.
        RC_ASSERT(r.time <= bound * (1 + 1e-6));
        RC_ASSERT(r.worst_other >= -1e-7);
      }
    }
  });
}

TEST_CASE("terminal controllers keep trajectories inside and halt them at the centroid") {
  tlmp::test::check_property("random triangles, bounds and gain limits", 150, [] {
    const Vertices v = random_triangle(10, 10);
    const ab::Triangulation t = one_triangle(v, {false, false, false});  // walls are fine
    ControllerOptions o = options(log_uniform(0.1, 10), 0.05);
    o.k_max = log_uniform(0.01, 100);
    const TerminalController c = tlmp::hybrid::make_terminal_controller(t, kQ, o);
    const Point centroid = (v[0] + v[1] + v[2]) / 3;
    RC_ASSERT((c.centroid - centroid).norm() <= 1e-12 * (1 + centroid.norm()));
    double farthest = 0;
    for (const Point& p : v) farthest = std::max(farthest, (centroid - p).norm());
    const double gain = std::min(o.k_max, o.u_max / farthest);
    RC_ASSERT(std::abs(c.gain - gain) <= 1e-9 * gain);
    double clearance = std::numeric_limits<double>::infinity();
    double fastest = 0;
    for (int i = 0; i < 3; ++i) {
      const Point& u = c.vertex_velocity[i];
      RC_ASSERT((u - gain * (centroid - v[i])).norm() <= 1e-9 * o.u_max);
      RC_ASSERT(u.norm() <= o.u_max);
      fastest = std::max(fastest, u.norm());
      for (int j = 0; j < 3; ++j) {
        if (j != i) clearance = std::min(clearance, -outward_normal(v, j).dot(u));
      }
      RC_ASSERT((c.normal[i] - outward_normal(v, i)).norm() <= 1e-12);
    }
    RC_ASSERT(c.invariance_margin > 0);
    RC_ASSERT(std::abs(c.invariance_margin - clearance) <= 1e-12 * o.u_max);
    RC_ASSERT(std::abs(c.input_margin - (o.u_max - fastest)) <= 1e-12 * o.u_max);
    // The exact flow for 30 time constants: inside all along, at the centroid at the end.
    std::vector<Point> starts(v.begin(), v.end());
    for (int k = 0; k < 3; ++k) starts.push_back(random_point_in(v));
    // Near the centroid the distances are at the rounding of the coordinates, which is that
    // of |centroid| (up to 14 here), not of the triangle's size (down to about 10^-3): a saved
    // case failed 5.6e-15 <= 4.7e-15 with a tolerance of 10^-12 × the size alone.
    constexpr int kSteps = 300;
    const double rounding = 1e-12 * farthest + 16 * std::numeric_limits<double>::epsilon() * centroid.norm();
    const FlowStep step = flow_step(c.field, 30 / c.gain / kSteps);
    const Barycentric barycentric(v);
    for (const Point& x0 : starts) {
      Point x = x0;
      for (int k = 0; k < kSteps; ++k) {
        const Point next = step(x);
        RC_ASSERT((next - centroid).norm() <= (x - centroid).norm() + rounding);
        x = next;
        for (double lambda : barycentric(x)) RC_ASSERT(lambda >= -1e-9);
      }
      RC_ASSERT((x - centroid).norm() <= 1e-9 * farthest + rounding);
    }
  });
}

TEST_CASE("hand-computed exit controllers") {
  const double r = 1 / std::sqrt(2.0);
  const Vertices right = {Point(0, 0), Point(1, 0), Point(0, 1)};
  const Vertices obtuse = {Point(0, 0), Point(1, 0), Point(-1, 1)};  // 135° at v0
  struct Case {
    const char* name;
    Vertices v;
    int exit_edge;
    double margin;
    Vertices velocity;
    double exit_speed, invariance_margin, height;
  };
  const double s = std::sqrt(0.96);
  const std::vector<Case> cases = {
      // Exit across the hypotenuse: the exit normal (1, 1)/√2 already points into both legs'
      // insides, so every vertex takes it; the legs are left at speed 1/√2.
      {"right, exit 0, margin 0", right, 0, 0, {Point(r, r), Point(r, r), Point(r, r)}, 1, r, r},
      // Exit across the leg x = 0: (−1, 0) slides along the leg y = 0 (margin 0).
      {"right, exit 1, margin 0", right, 1, 0, {Point(-1, 0), Point(-1, 0), Point(-1, 0)}, 1, 0, 1},
      // With margin 0.2, u_y ≥ 0.2 on the leg y = 0: the disc's point (−√0.96, 0.2) at v0 and
      // v1; v2 is only bound by the hypotenuse, which (−1, 0) clears by 1/√2.
      {"right, exit 1, margin 0.2", right, 1, 0.2,
       {Point(-s, 0.2), Point(-s, 0.2), Point(-1, 0)}, s, 0.2, 1},
      // Exit across edge 1 (x + y = 0, normal (−1, −1)/√2): at v0 (135°) the bound u_y ≥ 0
      // of edge 2 gives (−1, 0), speed sin 135° = 1/√2; at v1 the same; v2 takes the normal.
      {"obtuse, exit 1, margin 0", obtuse, 1, 0, {Point(-1, 0), Point(-1, 0), Point(-r, -r)}, r, 0, r},
  };
  for (const Case& k : cases) {
    INFO(k.name);
    const ExitController c = tlmp::hybrid::make_exit_controller(one_triangle(k.v), kQ, k.exit_edge,
                                                                options(1, k.margin));
    for (int i = 0; i < 3; ++i) {
      INFO("vertex " << i << ": " << c.vertex_velocity[i].transpose());
      CHECK((c.vertex_velocity[i] - k.velocity[i]).norm() <= 1e-9);
    }
    CHECK(c.exit_speed == Approx(k.exit_speed).margin(1e-9));
    CHECK(c.invariance_margin == Approx(k.invariance_margin).margin(1e-9));
    CHECK(c.input_margin == Approx(0).margin(1e-9));
    CHECK(c.height == Approx(k.height).margin(1e-12));
    CHECK(c.exit_time_bound() == Approx(k.height / k.exit_speed).margin(1e-9));
  }
  SECTION("docs/hybrid.md's worked example: F = [0, √0.96 − 1; 0, −0.2], g = (−√0.96, 0.2)") {
    const ExitController c = tlmp::hybrid::make_exit_controller(one_triangle(right), kQ, 1, options(1, 0.2));
    Eigen::Matrix2d f;
    f << 0, s - 1, 0, -0.2;
    CHECK((c.field.F - f).norm() <= 1e-9);
    CHECK((c.field.g - Point(-s, 0.2)).norm() <= 1e-9);
  }
  SECTION("the obtuse case's field: F = [0, 1 − 1/√2; 0, −1/√2], g = (−1, 0)") {
    const ExitController c = tlmp::hybrid::make_exit_controller(one_triangle(obtuse), kQ, 1, options(1, 0));
    Eigen::Matrix2d f;
    f << 0, 1 - r, 0, -r;
    CHECK((c.field.F - f).norm() <= 1e-9);
    CHECK((c.field.g - Point(-1, 0)).norm() <= 1e-9);
  }
}

TEST_CASE("interpolate: the affine field through three vertex velocities") {
  const Vertices v = {Point(0, 0), Point(1, 0), Point(0, 1)};
  // u(x) = diag(2, 3) x + (1, 2) at the vertices.
  const auto field = tlmp::hybrid::interpolate(v, {Point(1, 2), Point(3, 2), Point(1, 5)});
  Eigen::Matrix2d f;
  f << 2, 0, 0, 3;
  CHECK((field.F - f).norm() <= 1e-12);
  CHECK((field.g - Point(1, 2)).norm() <= 1e-12);
  CHECK((field(Point(0.25, 0.5)) - Point(1.5, 3.5)).norm() <= 1e-12);
  // A small triangle far from the origin keeps its precision (coordinates exact in binary).
  const Point o(1024, -1024);
  const double h = 1.0 / 1024;
  const auto far = tlmp::hybrid::interpolate({o, o + Point(h, 0), o + Point(0, h)},
                                             {Point(1, 0), Point(0, 1), Point(-1, -1)});
  CHECK((far.F - Eigen::Matrix2d{{-1024, -2048}, {1024, -1024}}).norm() <= 1e-9);
  CHECK((far(o + Point(h, 0)) - Point(0, 1)).norm() <= 1e-8);
  CHECK_THROWS_WITH(tlmp::hybrid::interpolate({Point(0, 0), Point(1, 1), Point(2, 2)},
                                              {Point(0, 0), Point(0, 0), Point(0, 0)}),
                    Catch::Matchers::Contains("degenerate"));
  CHECK_THROWS_WITH(tlmp::hybrid::interpolate({Point(0, 0), Point(1, 0), Point(0, 1)},
                                              {Point(0, 0), Point(NAN, 0), Point(0, 0)}),
                    Catch::Matchers::Contains("not finite"));
}

TEST_CASE("bad input: clear messages") {
  const Vertices right = {Point(0, 0), Point(1, 0), Point(0, 1)};
  const ab::Triangulation walled = one_triangle(right, {false, true, true});
  using tlmp::hybrid::make_exit_controller;
  using tlmp::hybrid::make_terminal_controller;
  CHECK_THROWS_MATCHES(make_exit_controller(walled, kQ, 0), std::invalid_argument,
                       Catch::Matchers::Message("make_exit_controller: edge 0 of triangle 0 has no neighbour "
                                      "(a wall cannot be an exit)"));
  CHECK_NOTHROW(make_exit_controller(walled, kQ, 1));
  for (int edge : {-1, 3}) {
    CHECK_THROWS_MATCHES(make_exit_controller(walled, kQ, edge), std::invalid_argument,
                         Catch::Matchers::Message("make_exit_controller: exit edge " + std::to_string(edge) +
                                        " of triangle 0 is not 0, 1 or 2"));
  }
  CHECK_THROWS_WITH(make_exit_controller(walled, TriangleId(4), 1),
                    Catch::Matchers::Contains("triangle 4 is out of range"));
  CHECK_THROWS_WITH(make_terminal_controller(walled, TriangleId(1)),
                    Catch::Matchers::Contains("triangle 1 is out of range"));
  CHECK_THROWS_AS(tlmp::hybrid::shared_edge(walled, TriangleId(1), kQ), std::invalid_argument);

  struct BadOptions {
    ControllerOptions options;
    const char* field;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<BadOptions> bad;
  for (double u : {0.0, -1.0, inf, nan}) bad.push_back({{u, 0.05, 10}, "u_max"});
  for (double m : {-0.1, 1.0, 2.0, nan}) bad.push_back({{1, m, 10}, "invariance_margin"});
  for (double k : {0.0, -1.0, nan}) bad.push_back({{1, 0.05, k}, "k_max"});
  for (const BadOptions& b : bad) {
    INFO(b.field);
    CHECK_THROWS_WITH(make_exit_controller(walled, kQ, 1, b.options),
                      Catch::Matchers::StartsWith("make_exit_controller: " + std::string(b.field)));
    CHECK_THROWS_WITH(make_terminal_controller(walled, kQ, b.options),
                      Catch::Matchers::StartsWith("make_terminal_controller: " + std::string(b.field)));
  }
}

TEST_CASE("impossible margins: ControllerError naming the triangle, edge and margin") {
  // Right triangle, exit across the hypotenuse: v0 needs u_x ≥ 0.8 and u_y ≥ 0.8, so |u| ≥ 1.13.
  const Vertices right = {Point(0, 0), Point(1, 0), Point(0, 1)};
  CHECK_THROWS_MATCHES(tlmp::hybrid::make_exit_controller(one_triangle(right), kQ, 0, options(1, 0.8)),
                       ControllerError,
                       Catch::Matchers::Predicate<ControllerError>([](const ControllerError& e) {
                         const std::string m = e.what();
                         return m.find("triangle 0, exit edge 0") != std::string::npos &&
                                m.find("invariance margin 0.8") != std::string::npos &&
                                m.find("vertex 0") != std::string::npos;
                       }));
  // 0.7 < sin 45° still works.
  CHECK_NOTHROW(tlmp::hybrid::make_exit_controller(one_triangle(right), kQ, 0, options(1, 0.7)));
  // A 178° triangle with margin 0.99: through an edge at the obtuse vertex the opposite vertex
  // has a 1° angle (sin 0.5° < 0.99); through the long edge the exit normal itself clears the
  // short edges by cos 1° > 0.99 at every vertex, so that controller exists, with speed 1.
  const double deg = kPi / 180;
  const Vertices needle = {Point(0, 0), Point(2, 0), Point(1, std::tan(1 * deg))};  // 178° at v2
  const ab::Triangulation t = one_triangle(needle);
  CHECK_THROWS_AS(tlmp::hybrid::make_exit_controller(t, kQ, 0, options(1, 0.99)), ControllerError);
  CHECK_THROWS_AS(tlmp::hybrid::make_exit_controller(t, kQ, 1, options(1, 0.99)), ControllerError);
  const ExitController c = tlmp::hybrid::make_exit_controller(t, kQ, 2, options(1, 0.99));
  CHECK(c.exit_speed == Approx(1).margin(1e-9));
  CHECK(c.invariance_margin >= 0.99);
}

TEST_CASE("shared_edge") {
  // Two triangles of the unit square across the diagonal.
  ab::Triangle a, b;
  a.vertex = {0, 1, 2};
  b.vertex = {1, 3, 2};
  a.neighbour[0] = TriangleId(1);
  b.neighbour[1] = TriangleId(0);
  const ab::Triangulation t({{0, 0}, {1, 0}, {0, 1}, {1, 1}}, {a, b}, {}, {{}}, true);
  CHECK(tlmp::hybrid::shared_edge(t, TriangleId(0), TriangleId(1)) == 0);
  CHECK(tlmp::hybrid::shared_edge(t, TriangleId(1), TriangleId(0)) == 1);
  CHECK_FALSE(tlmp::hybrid::shared_edge(t, TriangleId(0), TriangleId(0)));
  CHECK_FALSE(tlmp::hybrid::shared_edge(t, TriangleId(0), TriangleId(7)));
}

TEST_CASE("every interior edge of example1's triangulation gets a certified controller") {
  // The world's mesh asks for angles of at least 14°, so where refinement achieved it the
  // default margin 0.05 < sin 7° is feasible (docs/hybrid.md); with margin 0 every edge is.
  const auto world = ab::load_world(std::filesystem::path(TLMP_BENCHMARKS_DIR) / ".." / "worlds" /
                                    "example1.json");
  const ab::Triangulation t = ab::triangulate(world, world.mesh);
  std::size_t exits = 0;
  for (std::size_t q = 0; q < t.num_triangles(); ++q) {
    const ab::Triangle& triangle = t.triangle(TriangleId(static_cast<std::uint32_t>(q)));
    Vertices v;
    for (int i = 0; i < 3; ++i) v[i] = t.vertices()[triangle.vertex[i]];
    const double min_angle = std::min({angle(v, 0), angle(v, 1), angle(v, 2)});
    for (int e = 0; e < 3; ++e) {
      if (!triangle.neighbour[e]) continue;
      const TriangleId id(static_cast<std::uint32_t>(q));
      INFO("triangle " << q << ", edge " << e << ", min angle " << min_angle / kPi * 180);
      CHECK_NOTHROW(tlmp::hybrid::make_exit_controller(t, id, e, options(1, 0)));
      if (min_angle >= 14 * kPi / 180 - 1e-9) {
        const ExitController c = tlmp::hybrid::make_exit_controller(t, id, e, {});
        CHECK(c.invariance_margin >= 0.05);
        CHECK(c.exit_speed > 0);
        CHECK(*tlmp::hybrid::shared_edge(t, id, *triangle.neighbour[e]) == e);
        ++exits;
      }
    }
    CHECK_NOTHROW(tlmp::hybrid::make_terminal_controller(t, TriangleId(static_cast<std::uint32_t>(q))));
  }
  CHECK(exits > 100);
}

TEST_CASE("a sliver gets an exit controller with a relaxed margin, or an error when not relaxed") {
  // Apex angle 3° opposite exit edge 0: sin(1.5°) ≈ 0.026 < 0.05, so margin 0.05 is infeasible
  // at vertex 0; halving once (0.025) is feasible.
  const double deg = kPi / 180;
  const Vertices v = {Point(0, 0), Point(1, -std::tan(1.5 * deg)), Point(1, std::tan(1.5 * deg))};
  const ab::Triangulation t = one_triangle(v);
  ControllerOptions strict = options(1, 0.05);
  CHECK_THROWS_AS(tlmp::hybrid::make_exit_controller(t, kQ, 0, strict), ControllerError);
  ControllerOptions relaxed = strict;
  relaxed.relax_margin = true;
  const ExitController c = tlmp::hybrid::make_exit_controller(t, kQ, 0, relaxed);
  CHECK(c.invariance_margin >= 0.025 - 1e-9);
  CHECK(c.invariance_margin < 0.05);
  // The relaxed controller meets the conditions at the margin it reports.
  check_exit_certificate(v, 0, options(1, 0.025), c);
}
