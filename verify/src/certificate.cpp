// The bisimulation certificate of the triangle controllers (certificate.hpp, docs/verify.md
// "Controller certificate"). Every quantity is recomputed here from the controller's vertex
// velocities and the triangulation's own vertices — normals, heights, exit speed, exit-time
// bound, equilibrium, eigenvalues — and never read from the margins the controller stores, so
// that a controller built (or broken) by anyone is judged on what it does. The numerical half
// integrates the controller's field with the hybrid::Simulator (SUNDIALS CVODE with exact
// crossings by root finding) from vertices, edge points and random interior points.

#include "tlmp/verify/certificate.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cctype>
#include <cmath>
#include <complex>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <nlohmann/json.hpp>

namespace tlmp::verify {

namespace {

namespace ab = tlmp::abstraction;
namespace hy = tlmp::hybrid;
using Clock = std::chrono::steady_clock;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Relative tolerance of the algebraic checks (of u_max for velocities, of the triangle's
/// diameter for positions): rounding of correct controllers is ~1e-16 relative, and
/// make_exit_controller keeps its bounds 1e-12 u_max inside, so correct controllers pass while
/// any real violation (a velocity turned out of an edge) is far larger.
constexpr double kRelative = 1e-12;

/// A barycentric system whose determinant is below this fraction of max |u_i|² has no unique
/// equilibrium (the vertex velocities are collinear).
constexpr double kSingular = 1e-14;

/// A plan step starting closer than this (barycentric units) to its exit edge is a U-turn:
/// run_open_loop's kOnExitEdge, so that plan_controllers lists what run_open_loop uses.
constexpr double kOnExitEdge = 1e-6;

/// Without a finite exit-time bound (δ ≤ 0) the exit runs get this many diameter / u_max
/// seconds to leave: no bound is claimed, the runs only show whether and where they leave.
constexpr double kFallbackCrossings = 100;

/// The eigenvector condition number used in the terminal runs' time is capped here (a nearly
/// defective F); beyond it the predicted distance may be optimistic, which can only make the
/// check stricter.
constexpr double kMaxConditionNumber = 1e6;

/// Integration error allowance of the terminal distance check, in units of the simulator's
/// local error tolerance rtol |x*| + atol.
constexpr double kIntegrationErrorFactor = 100;

/// CVODE returns per numerical run (see run_options).
constexpr double kOutputsPerRun = 8;

/// Golden-ratio multiplier that spreads (triangle, edge) over the seed's bits.
constexpr std::uint64_t kSeedMix = 0x9E3779B97F4A7C15ULL;

std::string number(double v) {
  std::ostringstream out;
  out << std::setprecision(6) << v;
  return out.str();
}

std::string point_text(const Point& p) {
  std::ostringstream out;
  out << std::setprecision(6) << '(' << p.x() << ", " << p.y() << ')';
  return out.str();
}

double cross(const Point& a, const Point& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The triangle as the triangulation has it, with everything derived here: unit outward
/// normals (oriented away from the opposite vertex, not assumed from the orientation),
/// heights h_j (distance from v_j to the line of edge j), centroid and diameter.
struct Geometry {
  std::array<Point, 3> vertex;
  std::array<Point, 3> normal;
  std::array<double, 3> height{};
  Point centroid = Point::Zero();
  double diameter = 0;
};

Geometry geometry_of(const ab::Triangulation& t, TriangleId q, const char* where) {
  if (q.index() >= t.num_triangles()) {
    throw std::invalid_argument(std::string(where) + ": triangle " + std::to_string(q.value()) +
                                " is out of range (the triangulation has " +
                                std::to_string(t.num_triangles()) + " triangles)");
  }
  Geometry g;
  const ab::Triangle& triangle = t.triangle(q);
  for (int i = 0; i < 3; ++i) g.vertex[i] = t.vertices()[triangle.vertex[i]];
  for (int j = 0; j < 3; ++j) {
    const Point& a = g.vertex[(j + 1) % 3];
    const Point d = g.vertex[(j + 2) % 3] - a;
    Point n = Point(d.y(), -d.x()).normalized();
    if (n.dot(g.vertex[j] - a) > 0) n = -n;
    g.normal[j] = n;
    g.height[j] = n.dot(a - g.vertex[j]);
  }
  g.centroid = (g.vertex[0] + g.vertex[1] + g.vertex[2]) / 3.0;
  for (int i = 0; i < 3; ++i) {
    g.diameter = std::max(g.diameter, (g.vertex[(i + 1) % 3] - g.vertex[i]).norm());
  }
  return g;
}

/// The barycentric coordinate of x opposite vertex i (0 on edge i, 1 at vertex i).
double barycentric(const Geometry& g, int i, const Point& x) {
  const Point& a = g.vertex[(i + 1) % 3];
  const Point& b = g.vertex[(i + 2) % 3];
  return cross(b - a, x - a) / cross(b - a, g.vertex[i] - a);
}

/// The field the vertex velocities define, F [v1 − v0, v2 − v0] = [u1 − u0, u2 − u0] and
/// g = u0 − F v0, derived here and not taken from the controller.
hy::AffineField field_of(const Geometry& g, const std::array<Point, 3>& u) {
  Eigen::Matrix2d edges;
  edges << g.vertex[1] - g.vertex[0], g.vertex[2] - g.vertex[0];
  Eigen::Matrix2d differences;
  differences << u[1] - u[0], u[2] - u[0];
  hy::AffineField f;
  f.F = edges.transpose().partialPivLu().solve(differences.transpose()).transpose();
  f.g = u[0] - f.F * g.vertex[0];
  return f;
}

class Recorder {
 public:
  Recorder(TriangleId q, std::optional<int> exit_edge) : q_(q), exit_edge_(exit_edge) {}
  void add(Condition c, std::optional<int> vertex, std::optional<int> edge, double value,
           double bound, const std::string& what) {
    Violation v;
    v.triangle = q_;
    v.exit_edge = exit_edge_;
    v.condition = c;
    v.vertex = vertex;
    v.edge = edge;
    v.value = value;
    v.bound = bound;
    v.message = prefix() + what;
    violations_.push_back(std::move(v));
  }
  std::vector<Violation> take() { return std::move(violations_); }
  bool empty() const { return violations_.empty(); }

 private:
  std::string prefix() const {
    std::string p = "triangle " + std::to_string(q_.value());
    p += exit_edge_ ? ", exit edge " + std::to_string(*exit_edge_) : std::string(", terminal");
    return p + ": ";
  }
  TriangleId q_;
  std::optional<int> exit_edge_;
  std::vector<Violation> violations_;
};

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

/// The equilibrium of the field the vertex velocities define, in barycentric coordinates:
/// Σ λ_i u_i = 0, Σ λ_i = 1 (nothing when the velocities admit no unique one).
std::optional<Eigen::Vector3d> equilibrium_barycentric(const std::array<Point, 3>& u) {
  Eigen::Matrix3d m;
  m << u[0].x(), u[1].x(), u[2].x(), u[0].y(), u[1].y(), u[2].y(), 1, 1, 1;
  const double scale = std::max({u[0].squaredNorm(), u[1].squaredNorm(), u[2].squaredNorm()});
  if (!(std::abs(m.determinant()) > kSingular * scale)) return std::nullopt;
  return m.partialPivLu().solve(Eigen::Vector3d(0, 0, 1));
}

/// The spectrum of F as the terminal checks need it: the largest real part and the condition
/// number of the eigenvector matrix (‖e^{Ft}‖ ≤ κ e^{max Re λ · t} for diagonalisable F).
struct Spectrum {
  double max_real = 0;
  double min_real = 0;
  double condition = 1;
};

Spectrum spectrum_of(const Eigen::Matrix2d& F) {
  Spectrum s;
  const Eigen::EigenSolver<Eigen::Matrix2d> solver(F, true);
  const auto values = solver.eigenvalues();
  s.max_real = std::max(values[0].real(), values[1].real());
  s.min_real = std::min(values[0].real(), values[1].real());
  const Eigen::JacobiSVD<Eigen::Matrix2cd> svd(solver.eigenvectors());
  const auto sigma = svd.singularValues();
  s.condition = sigma[1] > 0 ? std::min(sigma[0] / sigma[1], kMaxConditionNumber)
                             : kMaxConditionNumber;
  if (!std::isfinite(s.condition)) s.condition = kMaxConditionNumber;
  return s;
}

void validate_options(const CertificateOptions& options, const char* where) {
  if (!(options.tolerance > 0 && options.tolerance < 1)) {
    throw std::invalid_argument(std::string(where) + ": tolerance must lie in (0, 1), got " +
                                number(options.tolerance));
  }
  if (!(options.controllers.u_max > 0) || !std::isfinite(options.controllers.u_max)) {
    throw std::invalid_argument(std::string(where) + ": u_max must be positive and finite, got " +
                                number(options.controllers.u_max));
  }
}

std::optional<int> valid_edge(int edge) {
  if (edge < 0 || edge > 2) return std::nullopt;
  return edge;
}

/// A start of a numerical run, and what to call it in messages.
struct Start {
  Point x = Point::Zero();
  std::optional<int> vertex;
  std::optional<int> edge;
  std::string what;
};

/// The starts: the vertices nudged inside by `tolerance` towards the centroid, edge_points
/// evenly spaced points on each listed edge, interior_points uniform random points (barycentric
/// uniform: a point of the unit square folded onto the triangle).
std::vector<Start> starts_of(const Geometry& g, const std::vector<int>& edges,
                             const CertificateOptions& options, std::uint64_t stream) {
  std::vector<Start> starts;
  for (int i = 0; i < 3; ++i) {
    starts.push_back({g.vertex[i] + options.tolerance * (g.centroid - g.vertex[i]), i,
                      std::nullopt, "vertex " + std::to_string(i)});
  }
  for (int j : edges) {
    const Point& a = g.vertex[(j + 1) % 3];
    const Point& b = g.vertex[(j + 2) % 3];
    for (std::size_t k = 1; k <= options.edge_points; ++k) {
      const double s = static_cast<double>(k) / static_cast<double>(options.edge_points + 1);
      starts.push_back({(1 - s) * a + s * b, std::nullopt, j, "a point of edge " + std::to_string(j)});
    }
  }
  std::mt19937_64 rng(options.seed ^ (kSeedMix * (stream + 1)));
  std::uniform_real_distribution<double> unit(0, 1);
  for (std::size_t k = 0; k < options.interior_points; ++k) {
    double a = unit(rng), b = unit(rng);
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    starts.push_back({g.vertex[0] + a * (g.vertex[1] - g.vertex[0]) + b * (g.vertex[2] - g.vertex[0]),
                      std::nullopt, std::nullopt, "an interior point"});
  }
  return starts;
}

/// The simulator's options for runs of `horizon` seconds: no samples are kept, so the output
/// step only sets how often CVODE returns; a few times per run is enough (slow fields on large
/// triangles would otherwise make millions of returns).
hy::SimulatorOptions run_options(hy::SimulatorOptions options, double horizon) {
  if (std::isfinite(horizon)) options.output_dt = std::max(options.output_dt, horizon / kOutputsPerRun);
  return options;
}

std::string start_text(const Start& s) { return "the run from " + s.what + " " + point_text(s.x); }

std::uint64_t stream_of(TriangleId q, int edge_code) {
  return 4 * static_cast<std::uint64_t>(q.value()) + static_cast<std::uint64_t>(edge_code);
}

std::string edge_text(const std::optional<TriangleId>& to) {
  return to ? "into triangle " + std::to_string(to->value()) : std::string("into a wall");
}

/// The triangle observation_violation's message names ("… triangle N …"), if any.
std::optional<TriangleId> named_triangle(const std::string& message) {
  const std::string key = "triangle ";
  const std::size_t at = message.find(key);
  if (at == std::string::npos) return std::nullopt;
  std::size_t end = at + key.size();
  std::uint64_t id = 0;
  bool digits = false;
  while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end])) && id < (1ULL << 32)) {
    id = 10 * id + static_cast<std::uint64_t>(message[end] - '0');
    digits = true;
    ++end;
  }
  if (!digits || id >= (1ULL << 32)) return std::nullopt;
  return TriangleId(static_cast<std::uint32_t>(id));
}

}  // namespace

std::string_view condition_name(Condition c) {
  switch (c) {
    case Condition::Geometry: return "geometry";
    case Condition::SharedEdge: return "shared-edge";
    case Condition::Invariance: return "invariance";
    case Condition::Flow: return "flow";
    case Condition::ExitSpeed: return "exit-speed";
    case Condition::InputBound: return "input-bound";
    case Condition::Convergence: return "convergence";
    case Condition::NumericalExit: return "numerical-exit";
    case Condition::NumericalTerminal: return "numerical-terminal";
    case Condition::ObservationPreserving: return "observation-preserving";
  }
  return "unknown";
}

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

std::vector<Violation> simulate_exit_controller(const ab::Triangulation& t,
                                                const hy::ExitController& controller,
                                                const CertificateOptions& options,
                                                ControllerCertificate* out) {
  validate_options(options, "simulate_exit_controller");
  const Geometry g = geometry_of(t, controller.triangle, "simulate_exit_controller");
  const std::optional<int> e = valid_edge(controller.exit_edge);
  Recorder r(controller.triangle, e);
  const auto finish = [&](std::size_t runs, double worst) {
    std::vector<Violation> violations = r.take();
    if (out != nullptr) {
      out->numerical_runs = runs;
      out->numerical_worst = worst;
      if (!violations.empty()) out->certified = false;
    }
    return violations;
  };
  if (!e) {
    r.add(Condition::NumericalExit, std::nullopt, controller.exit_edge, controller.exit_edge, 2,
          "the exit edge " + std::to_string(controller.exit_edge) + " is not 0, 1 or 2");
    return finish(0, 0);
  }
  const std::optional<TriangleId> successor = t.triangle(controller.triangle).neighbour[*e];

  // The bound h_e / δ, from the vertex velocities and the triangulation's vertices.
  double delta = kInfinity;
  for (const Point& u : controller.vertex_velocity) delta = std::min(delta, g.normal[*e].dot(u));
  const double bound = delta > 0 ? g.height[*e] / delta : kInfinity;
  const double slack = 1e-9 * std::max(1.0, std::isfinite(bound) ? bound : 1.0);
  const double allowed = std::isfinite(bound) ? bound * (1 + options.tolerance) + slack : kInfinity;
  const double horizon = std::isfinite(allowed)
                             ? allowed
                             : kFallbackCrossings * g.diameter / options.controllers.u_max;

  std::vector<int> edges;
  for (int j = 0; j < 3; ++j) {
    if (j != *e) edges.push_back(j);
  }
  const std::vector<Start> starts = starts_of(g, edges, options, stream_of(controller.triangle, *e));
  hy::Simulator simulator(t, run_options(options.simulator, horizon));
  double worst = 0;
  for (const Start& s : starts) {
    hy::RunResult run;
    try {
      run = simulator.run(controller.field, 0, s.x, controller.triangle, horizon, true);
    } catch (const std::exception& failure) {
      r.add(Condition::NumericalExit, s.vertex, s.edge, 0, allowed,
            start_text(s) + " failed: " + failure.what());
      continue;
    }
    if (run.reason != hy::StopReason::Crossed && run.reason != hy::StopReason::HitWall) {
      r.add(Condition::NumericalExit, s.vertex, s.edge, run.t, allowed,
            start_text(s) + " did not leave the triangle within " + number(horizon) +
                " s (it ended at " + point_text(run.x) +
                (run.reason == hy::StopReason::Converged ? ", at rest)" : ")"));
      continue;
    }
    const hy::Crossing& c = run.crossings.back();
    worst = std::max(worst, c.t);
    if (c.edge != *e || c.to != successor) {
      r.add(Condition::NumericalExit, s.vertex, c.edge, c.t, allowed,
            start_text(s) + " left through edge " + std::to_string(c.edge) + " " + edge_text(c.to) +
                " at t = " + number(c.t) + ", point " + point_text(c.x) + ", not through exit edge " +
                std::to_string(*e));
    } else if (!(c.t <= allowed)) {
      r.add(Condition::NumericalExit, s.vertex, s.edge, c.t, allowed,
            start_text(s) + " left through the exit edge at t = " + number(c.t) +
                " s, after the bound h0/δ = " + number(bound) + " s");
    }
  }
  return finish(starts.size(), worst);
}

std::vector<Violation> simulate_terminal_controller(const ab::Triangulation& t,
                                                    const hy::TerminalController& controller,
                                                    const CertificateOptions& options,
                                                    ControllerCertificate* out) {
  validate_options(options, "simulate_terminal_controller");
  const Geometry g = geometry_of(t, controller.triangle, "simulate_terminal_controller");
  Recorder r(controller.triangle, std::nullopt);
  const std::array<Point, 3>& u = controller.vertex_velocity;

  // The equilibrium and the decay rate the vertex velocities promise. x(t) − x* = e^{Ft}(x0 − x*)
  // with ‖e^{Ft}‖ ≤ κ e^{−kt}, k = −max Re λ(F), κ the eigenvector condition number (1 for the
  // terminal controller's F = −k I); |x0 − x*| ≤ diameter for x0 and x* in the triangle. Runs
  // last t_end = (ln(κ / tolerance) + 1) / k, so the exact flow ends within
  // tolerance · diameter / e of x*; the check allows tolerance · diameter plus the
  // integration error 100 (rtol |x*| + atol).
  Point target = g.centroid;
  bool have_target = false;
  if (u[0].allFinite() && u[1].allFinite() && u[2].allFinite()) {
    if (const auto lambda = equilibrium_barycentric(u)) {
      target = (*lambda)[0] * g.vertex[0] + (*lambda)[1] * g.vertex[1] + (*lambda)[2] * g.vertex[2];
      have_target = true;
    }
  }
  double rate = options.controllers.u_max / g.diameter;
  double condition = 1;
  if (have_target) {
    const Spectrum s = spectrum_of(field_of(g, u).F);
    if (s.max_real < 0) {
      rate = -s.max_real;
      condition = s.condition;
    }
  }
  const double t_end = (std::log(condition / options.tolerance) + 1) / rate;
  const double allowed =
      options.tolerance * g.diameter +
      kIntegrationErrorFactor * (options.simulator.rtol * target.norm() + options.simulator.atol);
  if (!have_target) {
    r.add(Condition::NumericalTerminal, std::nullopt, std::nullopt, 0, 0,
          "the vertex velocities admit no unique equilibrium to converge to");
  }

  std::vector<int> edges = {0, 1, 2};
  const std::vector<Start> starts = starts_of(g, edges, options, stream_of(controller.triangle, 3));
  hy::SimulatorOptions simulator_options = run_options(options.simulator, t_end);
  simulator_options.halt_speed = 0;  // run to t_end: convergence is judged by distance here
  hy::Simulator simulator(t, simulator_options);
  double worst = 0;
  for (const Start& s : starts) {
    hy::RunResult run;
    try {
      run = simulator.run(controller.field, 0, s.x, controller.triangle, t_end, true);
    } catch (const std::exception& failure) {
      r.add(Condition::NumericalTerminal, s.vertex, s.edge, 0, allowed,
            start_text(s) + " failed: " + failure.what());
      continue;
    }
    if (!run.crossings.empty()) {
      const hy::Crossing& c = run.crossings.back();
      r.add(Condition::NumericalTerminal, s.vertex, c.edge, c.t, 0,
            start_text(s) + " left the triangle through edge " + std::to_string(c.edge) + " " +
                edge_text(c.to) + " at t = " + number(c.t) + ", point " + point_text(c.x));
      continue;
    }
    if (!have_target) continue;
    const double distance = (run.x - target).norm();
    worst = std::max(worst, distance);
    if (!(distance <= allowed)) {
      r.add(Condition::NumericalTerminal, s.vertex, s.edge, distance, allowed,
            start_text(s) + " ended at " + point_text(run.x) + " after " + number(run.t) +
                " s, " + number(distance) + " from the equilibrium " + point_text(target) +
                " (allowed " + number(allowed) + ")");
    }
  }
  std::vector<Violation> violations = r.take();
  if (out != nullptr) {
    out->numerical_runs = starts.size();
    out->numerical_worst = worst;
    if (!violations.empty()) out->certified = false;
  }
  return violations;
}

std::vector<ControllerUse> all_controllers(const ab::Triangulation& t) {
  std::vector<ControllerUse> uses;
  for (std::size_t k = 0; k < t.num_triangles(); ++k) {
    const TriangleId q(static_cast<std::uint32_t>(k));
    const ab::Triangle& triangle = t.triangle(q);
    for (int e = 0; e < 3; ++e) {
      if (triangle.edge_kind[e] == ab::EdgeKind::Interior && triangle.neighbour[e]) {
        uses.push_back({q, triangle.neighbour[e]});
      }
    }
    uses.push_back({q, std::nullopt});
  }
  return uses;
}

std::vector<ControllerUse> plan_controllers(const ab::Triangulation& t, const planning::Plan& plan) {
  std::vector<ControllerUse> uses;
  if (!plan.satisfiable || (plan.prefix.empty() && plan.cycle.empty())) return uses;
  const auto add = [&](ControllerUse use) {
    if (std::find(uses.begin(), uses.end(), use) == uses.end()) uses.push_back(use);
  };
  // The steps as run_open_loop walks them: a halting plan's prefix ends at its goal (the cycle
  // is the goal once more); a recurrence plan runs prefix, cycle, cycle, … — two laps show
  // every (previous, current, next) triple, the second one entering cycle[0] from its end.
  std::vector<planning::PlanStep> steps;
  if (plan.halts) {
    steps = plan.prefix.empty() ? plan.cycle : plan.prefix;
  } else {
    steps = plan.prefix;
    for (int lap = 0; lap < 2; ++lap) steps.insert(steps.end(), plan.cycle.begin(), plan.cycle.end());
    if (!plan.cycle.empty()) steps.push_back(plan.cycle.front());
  }
  for (const planning::PlanStep& s : steps) {
    if (s.triangle.index() >= t.num_triangles()) {
      throw std::invalid_argument("plan_controllers: the plan's triangle " +
                                  std::to_string(s.triangle.value()) + " is out of range (" +
                                  std::to_string(t.num_triangles()) + " triangles)");
    }
  }
  const std::size_t last = plan.halts ? steps.size() : steps.size() - 1;
  for (std::size_t k = 0; k < last; ++k) {
    const TriangleId q = steps[k].triangle;
    if (plan.halts && k + 1 == steps.size()) {
      add({q, std::nullopt});
      break;
    }
    const TriangleId next = steps[k + 1].triangle;
    const std::optional<int> edge = hy::shared_edge(t, q, next);
    if (!edge) {
      throw std::invalid_argument("plan_controllers: plan step from triangle " +
                                  std::to_string(q.value()) + " to " + std::to_string(next.value()) +
                                  ": the triangles are not neighbours");
    }
    // A U-turn (entered by the exit edge) first runs the terminal controller: at the start when
    // the start point lies on the exit edge, later when the previous triangle is the next one.
    const bool u_turn =
        k == 0 ? barycentric(geometry_of(t, q, "plan_controllers"), *edge, steps[0].point) < kOnExitEdge
               : steps[k - 1].triangle == next;
    if (u_turn) add({q, std::nullopt});
    add({q, next});
  }
  return uses;
}

CertificateReport check_controllers(const ab::Triangulation& t, const ab::Workspace& w,
                                    std::span<const ControllerUse> uses,
                                    const CertificateOptions& options) {
  const auto start = Clock::now();
  validate_options(options, "check_controllers");
  for (const ControllerUse& use : uses) {
    if (use.triangle.index() >= t.num_triangles()) {
      throw std::invalid_argument("check_controllers: triangle " + std::to_string(use.triangle.value()) +
                                  " is out of range (the triangulation has " +
                                  std::to_string(t.num_triangles()) + " triangles)");
    }
    if (use.successor && !hy::shared_edge(t, use.triangle, *use.successor)) {
      throw std::invalid_argument("check_controllers: triangle " + std::to_string(use.successor->value()) +
                                  " is not a neighbour of triangle " +
                                  std::to_string(use.triangle.value()));
    }
  }

  CertificateReport report;
  std::vector<bool> built;  // whether the controller could be made (only those have margins)
  const auto append = [&](std::vector<Violation> found) {
    for (Violation& v : found) report.violations.push_back(std::move(v));
  };
  for (const ControllerUse& use : uses) {
    ControllerCertificate cert;
    cert.use = use;
    std::vector<Violation> found;
    bool made = true;
    if (use.successor) {
      ++report.exit_controllers;
      const int edge = *hy::shared_edge(t, use.triangle, *use.successor);
      cert.exit_edge = edge;
      try {
        const hy::ExitController c = hy::make_exit_controller(t, use.triangle, edge, options.controllers);
        found = check_exit_controller(t, c, *use.successor, options.controllers, &cert);
        if (options.numerical) {
          std::vector<Violation> numerical = simulate_exit_controller(t, c, options, &cert);
          found.insert(found.end(), numerical.begin(), numerical.end());
        }
      } catch (const hy::ControllerError& failure) {
        Recorder r(use.triangle, edge);
        r.add(Condition::ExitSpeed, std::nullopt, edge, 0, 0,
              std::string("no exit controller could be built: ") + failure.what());
        found = r.take();
        made = false;
      } catch (const std::invalid_argument& failure) {
        Recorder r(use.triangle, edge);
        r.add(Condition::Geometry, std::nullopt, edge, 0, 0,
              std::string("no exit controller could be built: ") + failure.what());
        found = r.take();
        made = false;
      }
    } else {
      ++report.terminal_controllers;
      try {
        const hy::TerminalController c = hy::make_terminal_controller(t, use.triangle, options.controllers);
        found = check_terminal_controller(t, c, options.controllers, &cert);
        if (options.numerical) {
          std::vector<Violation> numerical = simulate_terminal_controller(t, c, options, &cert);
          found.insert(found.end(), numerical.begin(), numerical.end());
        }
      } catch (const std::invalid_argument& failure) {
        Recorder r(use.triangle, std::nullopt);
        r.add(Condition::Geometry, std::nullopt, std::nullopt, 0, 0,
              std::string("no terminal controller could be built: ") + failure.what());
        found = r.take();
        made = false;
      }
    }
    cert.certified = found.empty();
    report.numerical_runs += cert.numerical_runs;
    report.certificates.push_back(cert);
    built.push_back(made);
    append(std::move(found));
  }

  // The weakest margins (only built controllers count; exit-only figures over exit controllers).
  bool first = true, first_exit = true;
  for (std::size_t k = 0; k < report.certificates.size(); ++k) {
    const ControllerCertificate& c = report.certificates[k];
    if (!built[k]) continue;
    if (first) {
      report.min_invariance_margin = c.invariance_margin;
      report.min_input_margin = c.input_margin;
      first = false;
    }
    report.min_invariance_margin = std::min(report.min_invariance_margin, c.invariance_margin);
    report.min_input_margin = std::min(report.min_input_margin, c.input_margin);
    if (!c.use.successor) continue;
    if (first_exit) {
      report.min_flow_margin = c.flow_margin;
      report.min_exit_speed = c.exit_speed;
      first_exit = false;
    }
    report.min_flow_margin = std::min(report.min_flow_margin, c.flow_margin);
    report.min_exit_speed = std::min(report.min_exit_speed, c.exit_speed);
    report.max_exit_time_bound = std::max(report.max_exit_time_bound, c.exit_time_bound);
  }

  if (const std::optional<std::string> failure = ab::observation_violation(t, w)) {
    report.observation_preserving = false;
    Violation v;
    v.triangle = named_triangle(*failure).value_or(TriangleId(0));
    v.condition = Condition::ObservationPreserving;
    v.message = *failure;
    report.violations.push_back(std::move(v));
  }
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

namespace {

using nlohmann::json;

/// A number, or null when it is not finite (JSON has no infinity).
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

template <class T>
json optional_json(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

json point_json(const Point& p) { return json::array({p.x(), p.y()}); }

json violation_json(const Violation& v) {
  return {{"triangle", v.triangle.value()},
          {"exit_edge", optional_json(v.exit_edge)},
          {"condition", std::string(condition_name(v.condition))},
          {"vertex", optional_json(v.vertex)},
          {"edge", optional_json(v.edge)},
          {"value", finite_or_null(v.value)},
          {"bound", finite_or_null(v.bound)},
          {"message", v.message}};
}

json certificate_json(const ControllerCertificate& c) {
  json j = {{"triangle", c.use.triangle.value()},
            {"successor", c.use.successor ? json(c.use.successor->value()) : json(nullptr)},
            {"terminal", !c.use.successor.has_value()},
            {"exit_edge", optional_json(c.exit_edge)},
            {"invariance_margin", finite_or_null(c.invariance_margin)},
            {"input_margin", finite_or_null(c.input_margin)},
            {"numerical_runs", c.numerical_runs},
            {"numerical_worst", finite_or_null(c.numerical_worst)},
            {"certified", c.certified}};
  if (c.use.successor) {
    j["flow_witness"] = point_json(c.flow_witness);
    j["flow_margin"] = finite_or_null(c.flow_margin);
    j["exit_speed"] = finite_or_null(c.exit_speed);
    j["exit_time_bound"] = finite_or_null(c.exit_time_bound);
  } else {
    j["equilibrium"] = point_json(c.equilibrium);
    j["equilibrium_barycentric_min"] = finite_or_null(c.equilibrium_barycentric_min);
    j["max_eigenvalue_real"] = finite_or_null(c.max_eigenvalue_real);
  }
  return j;
}

std::size_t certified_count(const CertificateReport& report) {
  return static_cast<std::size_t>(std::count_if(report.certificates.begin(), report.certificates.end(),
                                                 [](const ControllerCertificate& c) { return c.certified; }));
}

}  // namespace

std::string report_json(const CertificateReport& report, bool certificates) {
  json violations = json::array();
  for (const Violation& v : report.violations) violations.push_back(violation_json(v));
  json j = {{"certified", report.ok()},
            {"controllers", report.exit_controllers + report.terminal_controllers},
            {"exit_controllers", report.exit_controllers},
            {"terminal_controllers", report.terminal_controllers},
            {"certified_controllers", certified_count(report)},
            {"numerical_runs", report.numerical_runs},
            {"observation_preserving", report.observation_preserving},
            {"min_invariance_margin", finite_or_null(report.min_invariance_margin)},
            {"min_input_margin", finite_or_null(report.min_input_margin)},
            {"min_flow_margin", finite_or_null(report.min_flow_margin)},
            {"min_exit_speed", finite_or_null(report.min_exit_speed)},
            {"max_exit_time_bound", finite_or_null(report.max_exit_time_bound)},
            {"seconds", report.seconds},
            {"violations", violations}};
  if (certificates) {
    json list = json::array();
    for (const ControllerCertificate& c : report.certificates) list.push_back(certificate_json(c));
    j["certificates"] = list;
  }
  return j.dump(2);
}

std::string report_text(const CertificateReport& report) {
  std::ostringstream out;
  const std::size_t total = report.exit_controllers + report.terminal_controllers;
  out << "controllers:    " << total << " (" << report.exit_controllers << " exit, "
      << report.terminal_controllers << " terminal), " << certified_count(report) << " certified\n"
      << "numerical runs: " << report.numerical_runs
      << (report.numerical_runs == 0 ? " (numerical confirmation off)\n" : " (SUNDIALS CVODE)\n")
      << "observation:    " << (report.observation_preserving ? "preserving" : "NOT preserving") << '\n'
      << "weakest:        invariance margin " << number(report.min_invariance_margin)
      << ", input margin " << number(report.min_input_margin) << '\n';
  if (report.exit_controllers > 0) {
    out << "                flow margin " << number(report.min_flow_margin) << ", exit speed "
        << number(report.min_exit_speed) << ", exit-time bound " << number(report.max_exit_time_bound)
        << " s\n";
  }
  out << "time:           " << std::fixed << std::setprecision(3) << report.seconds << " s\n"
      << std::defaultfloat;
  if (report.ok()) {
    out << "result:         certified\n";
  } else {
    out << "result:         " << report.violations.size() << " violation"
        << (report.violations.size() == 1 ? "" : "s") << '\n';
    for (const Violation& v : report.violations) {
      out << "  [" << condition_name(v.condition) << "] " << v.message << '\n';
    }
  }
  return out.str();
}

}  // namespace tlmp::verify
