// What both halves of the controller certificate share (common.hpp).
#include "common.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace tlmp::verify::detail {

namespace ab = tlmp::abstraction;
namespace hy = tlmp::hybrid;

namespace {

/// A barycentric system whose determinant is below this fraction of max |u_i|² has no unique
/// equilibrium (the vertex velocities are collinear).
constexpr double kSingular = 1e-14;

/// The eigenvector condition number used in the terminal runs' time is capped here (a nearly
/// defective F); beyond it the predicted distance may be optimistic, which can only make the
/// check stricter.
constexpr double kMaxConditionNumber = 1e6;

double cross(const Point& a, const Point& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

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

void Recorder::add(Condition c, std::optional<int> vertex, std::optional<int> edge, double value,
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

std::string Recorder::prefix() const {
  std::string p = "triangle " + std::to_string(q_.value());
  p += exit_edge_ ? ", exit edge " + std::to_string(*exit_edge_) : std::string(", terminal");
  return p + ": ";
}

std::optional<Eigen::Vector3d> equilibrium_barycentric(const std::array<Point, 3>& u) {
  Eigen::Matrix3d m;
  m << u[0].x(), u[1].x(), u[2].x(), u[0].y(), u[1].y(), u[2].y(), 1, 1, 1;
  const double scale = std::max({u[0].squaredNorm(), u[1].squaredNorm(), u[2].squaredNorm()});
  if (!(std::abs(m.determinant()) > kSingular * scale)) return std::nullopt;
  return m.partialPivLu().solve(Eigen::Vector3d(0, 0, 1));
}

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

}  // namespace tlmp::verify::detail
