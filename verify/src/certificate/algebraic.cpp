// The algebraic half of the controller certificate (certificate.hpp, docs/verify.md
// "Controller certificate"): the bisimulation conditions of the triangle controllers —
// geometry, invariance, flow, exit speed, input bound, convergence — checked exactly on the
// vertex velocities, recomputed from the triangulation's own vertices (common.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "common.hpp"
#include "tlmp/verify/certificate.hpp"

namespace tlmp::verify {

using namespace detail;

namespace {

namespace ab = tlmp::abstraction;
namespace hy = tlmp::hybrid;

/// Relative tolerance of the algebraic checks (of u_max for velocities, of the triangle's
/// diameter for positions): rounding of correct controllers is ~1e-16 relative, and
/// make_exit_controller keeps its bounds 1e-12 u_max inside, so correct controllers pass while
/// any real violation (a velocity turned out of an edge) is far larger.
constexpr double kRelative = 1e-12;

/// Geometry: the controller's vertices and normals are the triangle's, its velocities finite,
/// and its field takes the value u_i at v_i. False when the velocities are unusable.
bool check_geometry(const Geometry& g, const std::array<Point, 3>& vertex,
                    const std::array<Point, 3>& normal, const std::array<Point, 3>& velocity,
                    const hy::AffineField& field, double u_max, Recorder& r) {
  bool usable = true;
  const double position_tolerance = kRelative * g.diameter;
  for (int i = 0; i < 3; ++i) {
    const double d = (vertex[i] - g.vertex[i]).norm();
    if (!(d <= position_tolerance)) {
      r.add(Condition::Geometry, i, std::nullopt, d, position_tolerance,
            "the controller's vertex " + std::to_string(i) + " " + point_text(vertex[i]) +
                " is not the triangle's " + point_text(g.vertex[i]) + " (distance " + number(d) + ")");
    }
    const double dn = (normal[i] - g.normal[i]).norm();
    if (!(dn <= kRelative)) {
      r.add(Condition::Geometry, std::nullopt, i, dn, kRelative,
            "the controller's normal of edge " + std::to_string(i) + " " + point_text(normal[i]) +
                " is not the unit outward normal " + point_text(g.normal[i]));
    }
    if (!velocity[i].allFinite()) {
      r.add(Condition::Geometry, i, std::nullopt, velocity[i].norm(), u_max,
            "the velocity at vertex " + std::to_string(i) + " is not finite");
      usable = false;
    }
  }
  if (!usable) return false;
  for (int i = 0; i < 3; ++i) {
    // Rounding of F v + g grows with |F| |v| + |g| (far from the origin |g| is large).
    const double scale = std::max(u_max, field.F.norm() * g.vertex[i].norm() + field.g.norm());
    const double tolerance = kRelative * scale;
    const double d = (field(g.vertex[i]) - velocity[i]).norm();
    if (!(d <= tolerance)) {
      r.add(Condition::Geometry, i, std::nullopt, d, tolerance,
            "the field at vertex " + std::to_string(i) + " " + point_text(g.vertex[i]) + " is " +
                point_text(field(g.vertex[i])) + ", not the vertex velocity " +
                point_text(velocity[i]) + " (difference " + number(d) + ")");
    }
  }
  return true;
}

/// Invariance at vertex i of edge j: n_j · u_i ≤ 0 (strict for terminal controllers).
/// Returns −n_j · u_i.
double check_invariance(const Geometry& g, const std::array<Point, 3>& u, int i, int j,
                        double u_max, bool strict, Recorder& r) {
  const double value = g.normal[j].dot(u[i]);
  const bool ok = strict ? value < 0 : value <= kRelative * u_max;
  if (!ok) {
    r.add(Condition::Invariance, i, j, value, 0,
          "invariance fails at vertex " + std::to_string(i) + " " + point_text(g.vertex[i]) +
              " on edge " + std::to_string(j) + ": n_" + std::to_string(j) + " · u_" +
              std::to_string(i) + " = " + number(value) + (strict ? " >= 0" : " > 0") +
              " (the velocity " + point_text(u[i]) + " points out of the triangle)");
  }
  return -value;
}

/// |u_i| ≤ u_max at every vertex; returns u_max − max_i |u_i|.
double check_input_bound(const Geometry& g, const std::array<Point, 3>& u, double u_max,
                         Recorder& r) {
  double fastest = 0;
  for (int i = 0; i < 3; ++i) {
    const double speed = u[i].norm();
    fastest = std::max(fastest, speed);
    if (!(speed <= u_max * (1 + kRelative))) {
      r.add(Condition::InputBound, i, std::nullopt, speed, u_max,
            "input bound fails at vertex " + std::to_string(i) + " " + point_text(g.vertex[i]) +
                ": |u_" + std::to_string(i) + "| = " + number(speed) + " > u_max = " + number(u_max));
    }
  }
  return u_max - fastest;
}

/// max over unit ξ of min_i ξ · u_i, exactly: the maximum of a minimum of three linear
/// functions on the circle lies where one of them is maximal on its own (ξ = u_i / |u_i|) or
/// where two are equal (ξ ⊥ u_i − u_j); all these candidates are enumerated.
std::pair<Point, double> flow_witness(const std::array<Point, 3>& u) {
  std::vector<Point> candidates;
  for (int i = 0; i < 3; ++i) {
    if (u[i].norm() > 0) candidates.push_back(u[i].normalized());
    for (int j = i + 1; j < 3; ++j) {
      const Point d = u[i] - u[j];
      if (!(d.norm() > 0)) continue;
      const Point perpendicular = Point(-d.y(), d.x()).normalized();
      candidates.push_back(perpendicular);
      candidates.push_back(-perpendicular);
    }
  }
  Point best = Point::Zero();
  double best_value = -kInfinity;
  for (const Point& xi : candidates) {
    const double value = std::min({xi.dot(u[0]), xi.dot(u[1]), xi.dot(u[2])});
    if (value > best_value) {
      best = xi;
      best_value = value;
    }
  }
  if (candidates.empty()) best_value = 0;  // every velocity is zero: no ξ does better than 0
  return {best, best_value};
}

}  // namespace

std::vector<Violation> check_exit_controller(const ab::Triangulation& t,
                                             const hy::ExitController& controller,
                                             TriangleId successor,
                                             const hy::ControllerOptions& options,
                                             ControllerCertificate* out) {
  const Geometry g = geometry_of(t, controller.triangle, "check_exit_controller");
  const std::optional<int> e = valid_edge(controller.exit_edge);
  Recorder r(controller.triangle, e);
  ControllerCertificate cert;
  cert.use = {controller.triangle, successor};
  cert.exit_edge = e;
  const double u_max = options.u_max;
  const auto finish = [&] {
    std::vector<Violation> violations = r.take();
    cert.certified = violations.empty();
    if (out != nullptr) *out = cert;
    return violations;
  };
  if (!e) {
    r.add(Condition::Geometry, std::nullopt, controller.exit_edge, controller.exit_edge, 2,
          "the exit edge " + std::to_string(controller.exit_edge) + " is not 0, 1 or 2");
    return finish();
  }

  // The exit edge is an interior edge shared with the claimed successor.
  const ab::Triangle& triangle = t.triangle(controller.triangle);
  const std::optional<TriangleId> across = triangle.neighbour[*e];
  if (triangle.edge_kind[*e] != ab::EdgeKind::Interior || across != successor) {
    const std::string kind = triangle.edge_kind[*e] == ab::EdgeKind::Interior ? "an interior edge"
                             : triangle.edge_kind[*e] == ab::EdgeKind::Boundary ? "a boundary edge"
                                                                                : "a hole edge";
    r.add(Condition::SharedEdge, std::nullopt, *e,
          across ? static_cast<double>(across->value()) : std::nan(""),
          static_cast<double>(successor.value()),
          "the exit edge is " + kind + (across ? " towards triangle " + std::to_string(across->value())
                                               : std::string(" without neighbour")) +
              ", not the edge shared with the claimed successor " +
              std::to_string(successor.value()));
  }

  const std::array<Point, 3>& u = controller.vertex_velocity;
  if (!check_geometry(g, controller.vertex, controller.normal, u, controller.field, u_max, r)) {
    cert.invariance_margin = cert.flow_margin = cert.exit_speed = -kInfinity;
    cert.exit_time_bound = kInfinity;
    return finish();
  }

  // Invariance of the non-exit edges: edge j contains every vertex but v_j.
  cert.invariance_margin = kInfinity;
  for (int j = 0; j < 3; ++j) {
    if (j == *e) continue;
    for (int i = 0; i < 3; ++i) {
      if (i == j) continue;
      cert.invariance_margin =
          std::min(cert.invariance_margin, check_invariance(g, u, i, j, u_max, false, r));
    }
  }

  // Flow condition with its optimal witness.
  const auto [xi, flow] = flow_witness(u);
  cert.flow_witness = xi;
  cert.flow_margin = flow;
  if (!(flow > 0)) {
    r.add(Condition::Flow, std::nullopt, std::nullopt, flow, 0,
          "flow condition fails: the best unit ξ = " + point_text(xi) + " has min_i ξ · u_i = " +
              number(flow) + " <= 0 (the vertex velocities admit an equilibrium in the triangle)");
  }

  // Exit speed δ = min_i n_e · u_i and the bound h_e / δ.
  int slowest = 0;
  for (int i = 1; i < 3; ++i) {
    if (g.normal[*e].dot(u[i]) < g.normal[*e].dot(u[slowest])) slowest = i;
  }
  cert.exit_speed = g.normal[*e].dot(u[slowest]);
  if (cert.exit_speed > 0) {
    cert.exit_time_bound = g.height[*e] / cert.exit_speed;
  } else {
    cert.exit_time_bound = kInfinity;
    r.add(Condition::ExitSpeed, slowest, *e, cert.exit_speed, 0,
          "exit speed fails at vertex " + std::to_string(slowest) + " " + point_text(g.vertex[slowest]) +
              ": δ = n_" + std::to_string(*e) + " · u_" + std::to_string(slowest) + " = " +
              number(cert.exit_speed) + " <= 0 (no finite exit-time bound)");
  }

  cert.input_margin = check_input_bound(g, u, u_max, r);
  return finish();
}

std::vector<Violation> check_terminal_controller(const ab::Triangulation& t,
                                                 const hy::TerminalController& controller,
                                                 const hy::ControllerOptions& options,
                                                 ControllerCertificate* out) {
  const Geometry g = geometry_of(t, controller.triangle, "check_terminal_controller");
  Recorder r(controller.triangle, std::nullopt);
  ControllerCertificate cert;
  cert.use = {controller.triangle, std::nullopt};
  const double u_max = options.u_max;
  const auto finish = [&] {
    std::vector<Violation> violations = r.take();
    cert.certified = violations.empty();
    if (out != nullptr) *out = cert;
    return violations;
  };
  const std::array<Point, 3>& u = controller.vertex_velocity;
  if (!check_geometry(g, controller.vertex, controller.normal, u, controller.field, u_max, r)) {
    cert.invariance_margin = -kInfinity;
    cert.max_eigenvalue_real = kInfinity;
    return finish();
  }

  // Invariance of every edge, strictly (the robot must never reach an edge).
  cert.invariance_margin = kInfinity;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      if (i == j) continue;
      cert.invariance_margin =
          std::min(cert.invariance_margin, check_invariance(g, u, i, j, u_max, true, r));
    }
  }

  // Convergence: the equilibrium −F⁻¹g (solved in barycentric coordinates) is interior and F
  // is Hurwitz.
  const std::optional<Eigen::Vector3d> lambda = equilibrium_barycentric(u);
  if (!lambda) {
    cert.equilibrium_barycentric_min = -kInfinity;
    r.add(Condition::Convergence, std::nullopt, std::nullopt, 0, 0,
          "convergence fails: the vertex velocities " + point_text(u[0]) + ", " + point_text(u[1]) +
              ", " + point_text(u[2]) + " admit no unique equilibrium");
  } else {
    cert.equilibrium = (*lambda)[0] * g.vertex[0] + (*lambda)[1] * g.vertex[1] + (*lambda)[2] * g.vertex[2];
    int least = 0;
    for (int i = 1; i < 3; ++i) {
      if ((*lambda)[i] < (*lambda)[least]) least = i;
    }
    cert.equilibrium_barycentric_min = (*lambda)[least];
    if (!(cert.equilibrium_barycentric_min > 0)) {
      r.add(Condition::Convergence, least, least, cert.equilibrium_barycentric_min, 0,
            "convergence fails: the equilibrium " + point_text(cert.equilibrium) +
                " is not interior (barycentric coordinate " + std::to_string(least) + " = " +
                number(cert.equilibrium_barycentric_min) + " <= 0)");
    }
  }
  const hy::AffineField field = field_of(g, u);
  cert.max_eigenvalue_real = spectrum_of(field.F).max_real;
  if (!(cert.max_eigenvalue_real < 0)) {
    r.add(Condition::Convergence, std::nullopt, std::nullopt, cert.max_eigenvalue_real, 0,
          "convergence fails: F is not Hurwitz (largest real part of its eigenvalues " +
              number(cert.max_eigenvalue_real) + " >= 0)");
  }

  cert.input_margin = check_input_bound(g, u, u_max, r);
  return finish();
}

}  // namespace tlmp::verify
