#pragma once
/// \file
/// Triangle controllers (docs/hybrid.md "Controllers"; Belta, Isler & Pappas 2005; Habets &
/// van Schuppen 2004), the continuous realisation of one discrete step of a plan (paper Sec. III
/// and [10] Sec. IV-C): an affine field u(x) = F x + g on a triangle, defined by one velocity
/// per vertex and barycentric interpolation, that drives every point of the triangle out
/// through the exit edge in finite time, or (terminal) halts it at the centroid.

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include <Eigen/Core>

#include "tlmp/abstraction/triangulation.hpp"

namespace tlmp::hybrid {

using abstraction::Point;
using abstraction::TriangleId;

/// u(x) = F x + g.
struct AffineField {
  Eigen::Matrix2d F = Eigen::Matrix2d::Zero();
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  Point operator()(const Point& x) const { return F * x + g; }
};

/// The affine field that takes the value velocity[i] at vertex[i] (barycentric interpolation);
/// throws std::invalid_argument for a degenerate triangle.
AffineField interpolate(const std::array<Point, 3>& vertex, const std::array<Point, 3>& velocity);

struct ControllerOptions {
  /// Input bound U = {u : |u| ≤ u_max} (Euclidean norm).
  double u_max = 1;
  /// Invariance margin as a fraction of u_max: n_j · u_i ≤ −margin · u_max on every non-exit
  /// facet F_j containing v_i, so trajectories stay strictly away from the non-exit edges'
  /// outside even under small numerical errors.
  double invariance_margin = 0.05;
  /// Terminal controller gain limit: k = min(k_max, u_max / max_i |c − v_i|).
  double k_max = 10;
  /// When no exit controller meets invariance_margin — a sliver triangle, whose angle θ at the
  /// vertex opposite the exit edge has sin(θ/2) < margin — halve the margin until one exists
  /// (down to 0, which every non-degenerate triangle admits); ExitController::invariance_margin
  /// says what was obtained. Off: such a triangle is a ControllerError.
  bool relax_margin = true;
};

/// Thrown when no controller with the requested margins exists (a degenerate triangle, or a
/// sliver with relax_margin off); the message names the triangle and the edge.
class ControllerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An exit controller for triangle `triangle` and exit edge `exit_edge` (edge i is opposite
/// vertex i, as in abstraction::Triangle). Vertex velocities maximise the minimum exit speed
/// δ = min_i n0 · u_i subject to invariance (with margin) and |u_i| ≤ u_max: the problem
/// separates per vertex into a 2-D program max n0·u over a disc cut by one or two half-planes,
/// solved exactly. Every trajectory leaves through the exit edge within h0 / δ, h0 being the
/// height of the triangle over the exit edge.
struct ExitController {
  TriangleId triangle;
  int exit_edge = 0;
  std::array<Point, 3> vertex;           ///< the triangle's vertices (counter-clockwise)
  std::array<Point, 3> vertex_velocity;  ///< u_i at vertex i
  std::array<Point, 3> normal;           ///< unit outward normal of edge j
  AffineField field;
  double exit_speed = 0;          ///< δ = min_i normal[exit] · u_i (> 0)
  double invariance_margin = 0;   ///< min of −normal[j] · u_i over non-exit facets j ∋ v_i (≥ 0)
  double input_margin = 0;        ///< u_max − max_i |u_i| (≥ 0)
  double height = 0;              ///< h0: distance from vertex[exit] to the exit edge
  double exit_time_bound() const { return height / exit_speed; }
};

/// The terminal controller u(x) = k (c − x) of Assumption 1(iii): vertex velocities
/// k (c − v_i), so every edge is invariant and trajectories converge to the centroid c.
struct TerminalController {
  TriangleId triangle;
  std::array<Point, 3> vertex;
  std::array<Point, 3> vertex_velocity;
  std::array<Point, 3> normal;
  AffineField field;
  Point centroid = Point::Zero();
  double gain = 0;                ///< k
  double invariance_margin = 0;   ///< min over all facets j ∋ v_i of −normal[j] · u_i (> 0)
  double input_margin = 0;        ///< u_max − max_i |u_i|
};

ExitController make_exit_controller(const abstraction::Triangulation& t, TriangleId q,
                                    int exit_edge, const ControllerOptions& options = {});
TerminalController make_terminal_controller(const abstraction::Triangulation& t, TriangleId q,
                                            const ControllerOptions& options = {});

/// The edge of q shared with its neighbour q2, if they are neighbours.
std::optional<int> shared_edge(const abstraction::Triangulation& t, TriangleId q, TriangleId q2);

}  // namespace tlmp::hybrid
