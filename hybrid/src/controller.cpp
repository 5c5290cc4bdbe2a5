// Triangle controllers (docs/hybrid.md "Controllers"): the exit controller's vertex
// velocities as the exact solution of a 2-D program per vertex, and the terminal controller.
#include "tlmp/hybrid/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/LU>

namespace tlmp::hybrid {

namespace {

/// The programs are solved with the disc shrunk and the half-planes pushed inwards by this
/// fraction of u_max, so that the velocities satisfy the requested bounds exactly in floating
/// point (rounding errors are ~1e-16 u_max); the exit speed loses at most ~1e-12 relative.
constexpr double kSlack = 1e-12;
/// Tolerance, relative to u_max, of the candidates' feasibility test against the tightened
/// program (candidates lie on its boundary up to rounding); far below kSlack.
constexpr double kFeasibilityTolerance = 1e-14;
/// A triangle whose doubled area is below this fraction of its squared longest edge has no
/// well-defined affine interpolation.
constexpr double kDegenerate = 1e-12;

/// n · u ≤ bound.
struct HalfPlane {
  Point normal;
  double bound = 0;
};

std::string describe(const Point& p) {
  std::ostringstream out;
  out.precision(17);
  out << '(' << p.x() << ", " << p.y() << ')';
  return out.str();
}

std::string triangle_name(TriangleId q) { return "triangle " + std::to_string(q.value()); }

void validate_options(const ControllerOptions& options, const char* where) {
  const auto fail = [&](const std::string& what, double value) {
    std::ostringstream out;
    out << where << ": " << what << " (got " << value << ')';
    throw std::invalid_argument(out.str());
  };
  if (!(options.u_max > 0) || !std::isfinite(options.u_max)) {
    fail("u_max must be positive and finite", options.u_max);
  }
  if (!(options.invariance_margin >= 0 && options.invariance_margin < 1)) {
    fail("invariance_margin must lie in [0, 1)", options.invariance_margin);
  }
  if (!(options.k_max > 0)) fail("k_max must be positive", options.k_max);
}

void validate_triangle(const abstraction::Triangulation& t, TriangleId q, const char* where) {
  if (q.index() >= t.num_triangles()) {
    throw std::invalid_argument(std::string(where) + ": " + triangle_name(q) +
                                " is out of range (the triangulation has " +
                                std::to_string(t.num_triangles()) + " triangles)");
  }
}

std::array<Point, 3> triangle_vertices(const abstraction::Triangulation& t, TriangleId q) {
  const abstraction::Triangle& triangle = t.triangle(q);
  std::array<Point, 3> vertex;
  for (int i = 0; i < 3; ++i) vertex[i] = t.vertices()[triangle.vertex[i]];
  return vertex;
}

/// Unit outward normal of edge j (from v[j+1] to v[j+2]) of a counter-clockwise triangle: the
/// edge direction turned clockwise.
std::array<Point, 3> outward_normals(const std::array<Point, 3>& vertex) {
  std::array<Point, 3> normal;
  for (int j = 0; j < 3; ++j) {
    const Point d = vertex[(j + 2) % 3] - vertex[(j + 1) % 3];
    normal[j] = Point(d.y(), -d.x()).normalized();
  }
  return normal;
}

bool feasible(const Point& u, const std::vector<HalfPlane>& constraints, double radius,
              double tolerance) {
  if (u.norm() > radius + tolerance) return false;
  return std::all_of(constraints.begin(), constraints.end(), [&](const HalfPlane& h) {
    return h.normal.dot(u) <= h.bound + tolerance;
  });
}

/// The candidates for the optimum of a linear objective over the disc |u| ≤ radius cut by the
/// half-planes: the optimum lies on the boundary, so at the disc's own optimum, at a vertex of
/// the feasible region (a chord endpoint or the meeting point of two constraint lines), or on a
/// whole optimal segment, whose endpoints are such vertices.
std::vector<Point> candidates(const Point& objective, const std::vector<HalfPlane>& constraints,
                              double radius) {
  std::vector<Point> result = {radius * objective};
  for (const HalfPlane& h : constraints) {
    if (std::abs(h.bound) > radius) continue;  // the line misses the disc
    const Point foot = h.bound * h.normal;
    const Point along(-h.normal.y(), h.normal.x());
    const double half_chord = std::sqrt(radius * radius - h.bound * h.bound);
    result.push_back(foot + half_chord * along);
    result.push_back(foot - half_chord * along);
  }
  for (std::size_t a = 0; a < constraints.size(); ++a) {
    for (std::size_t b = a + 1; b < constraints.size(); ++b) {
      Eigen::Matrix2d lines;
      lines.row(0) = constraints[a].normal.transpose();
      lines.row(1) = constraints[b].normal.transpose();
      if (std::abs(lines.determinant()) <= std::numeric_limits<double>::epsilon()) continue;
      result.push_back(lines.partialPivLu().solve(
          Eigen::Vector2d(constraints[a].bound, constraints[b].bound)));
    }
  }
  return result;
}

/// max objective · u subject to |u| ≤ radius and the half-planes, solved exactly by
/// enumeration of the candidates; nothing when the feasible set is empty.
std::optional<Point> solve_vertex_program(const Point& objective,
                                          const std::vector<HalfPlane>& constraints,
                                          double radius, double tolerance) {
  std::optional<Point> best;
  for (const Point& u : candidates(objective, constraints, radius)) {
    if (!feasible(u, constraints, radius, tolerance)) continue;
    if (!best || objective.dot(u) > objective.dot(*best)) best = u;
  }
  return best;
}

/// The non-exit facets containing vertex i: edge j contains every vertex but v_j.
std::vector<int> constrained_facets(int exit_edge, int i) {
  std::vector<int> facets;
  for (int j = 0; j < 3; ++j) {
    if (j != exit_edge && j != i) facets.push_back(j);
  }
  return facets;
}

[[noreturn]] void no_controller(TriangleId q, int exit_edge, const ControllerOptions& options,
                                int i, const std::string& why) {
  std::ostringstream out;
  out << triangle_name(q) << ", exit edge " << exit_edge
      << ": no exit controller with invariance margin " << options.invariance_margin
      << " (u_max " << options.u_max << "): at vertex " << i << ' ' << why;
  throw ControllerError(out.str());
}

}  // namespace

AffineField interpolate(const std::array<Point, 3>& vertex, const std::array<Point, 3>& velocity) {
  for (int i = 0; i < 3; ++i) {
    if (!vertex[i].allFinite() || !velocity[i].allFinite()) {
      throw std::invalid_argument("interpolate: vertex " + std::to_string(i) + " " +
                                  describe(vertex[i]) + " or its velocity " +
                                  describe(velocity[i]) + " is not finite");
    }
  }
  // In coordinates relative to v0, so that a small triangle far from the origin keeps its
  // precision: F [v1 − v0, v2 − v0] = [u1 − u0, u2 − u0], then g = u0 − F v0.
  Eigen::Matrix2d edges;
  edges << vertex[1] - vertex[0], vertex[2] - vertex[0];
  Eigen::Matrix2d differences;
  differences << velocity[1] - velocity[0], velocity[2] - velocity[0];
  const double longest = std::max({(vertex[1] - vertex[0]).squaredNorm(),
                                   (vertex[2] - vertex[0]).squaredNorm(),
                                   (vertex[2] - vertex[1]).squaredNorm()});
  if (!(std::abs(edges.determinant()) > kDegenerate * longest)) {
    throw std::invalid_argument("interpolate: the triangle " + describe(vertex[0]) + ", " +
                                describe(vertex[1]) + ", " + describe(vertex[2]) +
                                " is degenerate");
  }
  AffineField field;
  field.F = edges.transpose().partialPivLu().solve(differences.transpose()).transpose();
  field.g = velocity[0] - field.F * vertex[0];
  return field;
}

namespace {

/// The exit controller with exactly options.invariance_margin, or ControllerError.
ExitController exit_controller_with_margin(const abstraction::Triangulation& t, TriangleId q,
                                           int exit_edge, const ControllerOptions& options) {
  constexpr const char* kWhere = "make_exit_controller";
  validate_triangle(t, q, kWhere);
  if (exit_edge < 0 || exit_edge > 2) {
    throw std::invalid_argument(std::string(kWhere) + ": exit edge " + std::to_string(exit_edge) +
                                " of " + triangle_name(q) + " is not 0, 1 or 2");
  }
  if (!t.triangle(q).neighbour[exit_edge]) {
    throw std::invalid_argument(std::string(kWhere) + ": edge " + std::to_string(exit_edge) +
                                " of " + triangle_name(q) +
                                " has no neighbour (a wall cannot be an exit)");
  }
  validate_options(options, kWhere);

  ExitController c;
  c.triangle = q;
  c.exit_edge = exit_edge;
  c.vertex = triangle_vertices(t, q);
  c.normal = outward_normals(c.vertex);
  const Point& exit_normal = c.normal[exit_edge];
  const double u_max = options.u_max;
  const double margin = options.invariance_margin;
  const double radius = (1 - kSlack) * u_max;
  const double bound = -(margin + kSlack) * u_max;

  c.exit_speed = std::numeric_limits<double>::infinity();
  c.invariance_margin = std::numeric_limits<double>::infinity();
  double fastest = 0;
  for (int i = 0; i < 3; ++i) {
    std::vector<HalfPlane> constraints;
    for (int j : constrained_facets(exit_edge, i)) constraints.push_back({c.normal[j], bound});
    const std::optional<Point> best =
        solve_vertex_program(exit_normal, constraints, radius, kFeasibilityTolerance * u_max);
    if (!best) no_controller(q, exit_edge, options, i, "no velocity satisfies the invariance");
    const double speed = exit_normal.dot(*best);
    if (!(speed > 0)) {
      std::ostringstream why;
      why << "the best exit speed is " << speed << " <= 0";
      no_controller(q, exit_edge, options, i, why.str());
    }
    // The certificate: the requested bounds hold without tolerance.
    if (!feasible(*best, {}, u_max, 0)) no_controller(q, exit_edge, options, i, "|u| > u_max");
    for (int j : constrained_facets(exit_edge, i)) {
      const double clearance = -c.normal[j].dot(*best);
      if (!(clearance >= margin * u_max)) {
        no_controller(q, exit_edge, options, i, "the invariance margin is not met");
      }
      c.invariance_margin = std::min(c.invariance_margin, clearance);
    }
    c.vertex_velocity[i] = *best;
    c.exit_speed = std::min(c.exit_speed, speed);
    fastest = std::max(fastest, best->norm());
  }
  c.field = interpolate(c.vertex, c.vertex_velocity);
  c.input_margin = u_max - fastest;
  c.height = exit_normal.dot(c.vertex[(exit_edge + 1) % 3] - c.vertex[exit_edge]);
  return c;
}

/// Below this fraction of u_max a relaxed margin is taken as 0 (any margin ≥ 0 certifies the
/// invariance; the margin only buys robustness to numerical error).
constexpr double kSmallestRelaxedMargin = 1e-4;

}  // namespace

ExitController make_exit_controller(const abstraction::Triangulation& t, TriangleId q,
                                    int exit_edge, const ControllerOptions& options) {
  ControllerOptions attempt = options;
  for (;;) {
    try {
      return exit_controller_with_margin(t, q, exit_edge, attempt);
    } catch (const ControllerError&) {
      if (!options.relax_margin || attempt.invariance_margin == 0) throw;
      // A sliver: at the vertex opposite the exit edge the velocity must point into the
      // triangle's angle θ with clearance m from both sides, which needs sin(θ/2) ≥ m.
      attempt.invariance_margin =
          attempt.invariance_margin / 2 < kSmallestRelaxedMargin ? 0 : attempt.invariance_margin / 2;
    }
  }
}

TerminalController make_terminal_controller(const abstraction::Triangulation& t, TriangleId q,
                                            const ControllerOptions& options) {
  constexpr const char* kWhere = "make_terminal_controller";
  validate_triangle(t, q, kWhere);
  validate_options(options, kWhere);

  TerminalController c;
  c.triangle = q;
  c.vertex = triangle_vertices(t, q);
  c.normal = outward_normals(c.vertex);
  c.centroid = (c.vertex[0] + c.vertex[1] + c.vertex[2]) / 3.0;
  double farthest = 0;
  for (const Point& v : c.vertex) farthest = std::max(farthest, (c.centroid - v).norm());
  c.gain = std::min(options.k_max, (1 - kSlack) * options.u_max / farthest);
  double fastest = 0;
  c.invariance_margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    c.vertex_velocity[i] = c.gain * (c.centroid - c.vertex[i]);
    fastest = std::max(fastest, c.vertex_velocity[i].norm());
    for (int j = 0; j < 3; ++j) {
      if (j != i) c.invariance_margin = std::min(c.invariance_margin, -c.normal[j].dot(c.vertex_velocity[i]));
    }
  }
  c.field = interpolate(c.vertex, c.vertex_velocity);
  c.input_margin = options.u_max - fastest;
  return c;
}

std::optional<int> shared_edge(const abstraction::Triangulation& t, TriangleId q, TriangleId q2) {
  validate_triangle(t, q, "shared_edge");
  const abstraction::Triangle& triangle = t.triangle(q);
  for (int i = 0; i < 3; ++i) {
    if (triangle.neighbour[i] == q2) return i;
  }
  return std::nullopt;
}

}  // namespace tlmp::hybrid
