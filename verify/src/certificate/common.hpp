#pragma once
// What the algebraic and the numerical halves of the controller certificate share: the
// triangle's geometry recomputed from the triangulation's own vertices, the field the vertex
// velocities define, its equilibrium and spectrum, the violation recorder and number formats.
// Every quantity is derived here and never read from the margins the controller stores.

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/hybrid/controller.hpp"
#include "tlmp/verify/certificate.hpp"

namespace tlmp::verify::detail {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A number with six significant digits, for messages.
std::string number(double v);
/// A point "(x, y)" with six significant digits, for messages.
std::string point_text(const Point& p);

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

/// The geometry of triangle q; std::invalid_argument naming `where` when q is out of range.
Geometry geometry_of(const abstraction::Triangulation& t, TriangleId q, const char* where);

/// The barycentric coordinate of x opposite vertex i (0 on edge i, 1 at vertex i).
double barycentric(const Geometry& g, int i, const Point& x);

/// The field the vertex velocities define, F [v1 − v0, v2 − v0] = [u1 − u0, u2 − u0] and
/// g = u0 − F v0, derived here and not taken from the controller.
hybrid::AffineField field_of(const Geometry& g, const std::array<Point, 3>& u);

/// The violations found for one controller (triangle q, exit edge or terminal), each message
/// prefixed with the controller's name.
class Recorder {
 public:
  Recorder(TriangleId q, std::optional<int> exit_edge) : q_(q), exit_edge_(exit_edge) {}
  void add(Condition c, std::optional<int> vertex, std::optional<int> edge, double value,
           double bound, const std::string& what);
  std::vector<Violation> take() { return std::move(violations_); }
  bool empty() const { return violations_.empty(); }

 private:
  std::string prefix() const;
  TriangleId q_;
  std::optional<int> exit_edge_;
  std::vector<Violation> violations_;
};

/// The equilibrium of the field the vertex velocities define, in barycentric coordinates:
/// Σ λ_i u_i = 0, Σ λ_i = 1 (nothing when the velocities admit no unique one).
std::optional<Eigen::Vector3d> equilibrium_barycentric(const std::array<Point, 3>& u);

/// The spectrum of F as the terminal checks need it: the largest real part and the condition
/// number of the eigenvector matrix (‖e^{Ft}‖ ≤ κ e^{max Re λ · t} for diagonalisable F).
struct Spectrum {
  double max_real = 0;
  double min_real = 0;
  double condition = 1;
};

Spectrum spectrum_of(const Eigen::Matrix2d& F);

/// std::invalid_argument naming `where` for a tolerance outside (0, 1) or a bad u_max.
void validate_options(const CertificateOptions& options, const char* where);

/// The edge when it is 0, 1 or 2.
std::optional<int> valid_edge(int edge);

}  // namespace tlmp::verify::detail
