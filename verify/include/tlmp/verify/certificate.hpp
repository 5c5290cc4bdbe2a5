#pragma once
/// \file
/// The bisimulation certificate of the triangle controllers (paper Sec. I and III; Habets &
/// van Schuppen 2004, Belta, Isler & Pappas 2005): every controller a plan uses — or every
/// (triangle, exit edge) pair of the abstraction — is checked, not assumed, to realise its
/// discrete transition from every point of its triangle. Two independent checks:
///
/// 1. Algebraic, with explicit margins, from the controller's vertex velocities alone (the
///    field being affine, conditions at the vertices hold on the whole triangle by convexity):
///    invariance of the non-exit edges, the flow condition with its witness ξ, the input bound,
///    the exit-time bound h0/δ, the exit edge shared with the claimed successor; for terminal
///    controllers invariance of every edge and convergence to an interior equilibrium.
/// 2. Numerical, by SUNDIALS (hybrid::Simulator): trajectories from the vertices, points on
///    every edge and random interior points must leave through the exit edge within the bound
///    (terminal: stay inside and converge).
///
/// Plus observation preservation of the triangulation (Sec. III).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/hybrid/controller.hpp"
#include "tlmp/hybrid/simulator.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::verify {

using abstraction::Point;
using abstraction::TriangleId;

/// The inequality (or property) a certificate checks; each violation names one.
enum class Condition : std::uint8_t {
  Geometry,           ///< the controller's vertices / normals / field are not those of its triangle
  SharedEdge,         ///< the exit edge is not an interior edge shared with the claimed successor
  Invariance,         ///< n_j · u_i ≤ 0 at a vertex i of a non-exit edge j (terminal: every edge)
  Flow,               ///< flow condition: some ξ with ξ · u_i > 0 at all three vertices
  ExitSpeed,          ///< δ = min_i n_exit · u_i > 0 (the exit-time bound h0/δ is finite)
  InputBound,         ///< |u_i| ≤ u_max at every vertex (so |u(x)| ≤ u_max on the triangle)
  Convergence,        ///< terminal: the equilibrium −F⁻¹g lies in the interior and F is Hurwitz
  NumericalExit,      ///< a simulated run did not leave through the exit edge within h0/δ
  NumericalTerminal,  ///< a simulated run under a terminal controller left or did not converge
  ObservationPreserving,  ///< the triangulation is not observation preserving (Sec. III)
};

/// The name used in reports: "geometry", "shared-edge", "invariance", "flow", "exit-speed",
/// "input-bound", "convergence", "numerical-exit", "numerical-terminal",
/// "observation-preserving".
std::string_view condition_name(Condition c);

/// One violated condition, with the value found and the bound it had to respect.
struct Violation {
  TriangleId triangle;
  std::optional<int> exit_edge;   ///< nothing for a terminal controller / the triangulation
  Condition condition = Condition::Geometry;
  std::optional<int> vertex;      ///< the vertex i of the inequality, when it has one
  std::optional<int> edge;        ///< the edge j of the inequality, when it has one
  double value = 0;               ///< e.g. n_j · u_i
  double bound = 0;               ///< e.g. 0 (value ≤ bound required)
  std::string message;            ///< one sentence: which inequality, its value, the point
};

/// Which controller of a triangle: an exit controller towards `successor`, or (nothing) the
/// terminal controller.
struct ControllerUse {
  TriangleId triangle;
  std::optional<TriangleId> successor;
  bool operator==(const ControllerUse&) const = default;
};

/// The certificate of one controller: the margins found (all ≥ 0 when certified).
struct ControllerCertificate {
  ControllerUse use;
  std::optional<int> exit_edge;
  double invariance_margin = 0;  ///< min over the checked (i, j) of −n_j · u_i
  double input_margin = 0;       ///< u_max − max_i |u_i|
  /// Flow condition: the unit witness ξ maximising min_i ξ · u_i, and that minimum (> 0).
  Point flow_witness = Point::Zero();
  double flow_margin = 0;
  double exit_speed = 0;         ///< δ = min_i n_exit · u_i (exit controllers)
  double exit_time_bound = 0;    ///< h0 / δ (exit controllers)
  /// Terminal controllers: the equilibrium, its least barycentric coordinate (> 0: interior)
  /// and the largest real part of F's eigenvalues (< 0: Hurwitz).
  Point equilibrium = Point::Zero();
  double equilibrium_barycentric_min = 0;
  double max_eigenvalue_real = 0;
  /// Numerical confirmation: runs made and the longest exit time seen (exit controllers) or
  /// the largest final distance to the equilibrium (terminal).
  std::size_t numerical_runs = 0;
  double numerical_worst = 0;
  bool certified = false;
};

struct CertificateOptions {
  hybrid::ControllerOptions controllers;  ///< the controllers are built with these
  hybrid::SimulatorOptions simulator;
  bool numerical = true;                  ///< run the SUNDIALS confirmation
  std::size_t edge_points = 3;            ///< points per edge (besides the vertices)
  std::size_t interior_points = 5;        ///< random interior points per controller
  std::uint64_t seed = 0;                 ///< for the interior points
  /// Slack of the numerical checks relative to the triangle's size (positions) and to the
  /// bound h0/δ (times): integration error, not controller error.
  double tolerance = 1e-7;
};

/// The algebraic checks of one exit controller as given (not rebuilt, so that tests can break
/// it), against triangle `controller.triangle` of `t` and the claimed successor. Fills `out`
/// (margins) when given; returns every violated inequality.
std::vector<Violation> check_exit_controller(const abstraction::Triangulation& t,
                                             const hybrid::ExitController& controller,
                                             TriangleId successor,
                                             const hybrid::ControllerOptions& options,
                                             ControllerCertificate* out = nullptr);

/// The algebraic checks of one terminal controller as given.
std::vector<Violation> check_terminal_controller(const abstraction::Triangulation& t,
                                                 const hybrid::TerminalController& controller,
                                                 const hybrid::ControllerOptions& options,
                                                 ControllerCertificate* out = nullptr);

/// The numerical confirmation of one exit controller by SUNDIALS: every run from a vertex
/// (nudged inside by `tolerance`), an edge point or a random interior point must cross the
/// exit edge (into the successor) within h0/δ · (1 + tolerance).
std::vector<Violation> simulate_exit_controller(const abstraction::Triangulation& t,
                                                const hybrid::ExitController& controller,
                                                const CertificateOptions& options,
                                                ControllerCertificate* out = nullptr);

/// The numerical confirmation of one terminal controller: every run stays in the triangle and
/// ends within `tolerance` × size of the equilibrium after the time the gain predicts.
std::vector<Violation> simulate_terminal_controller(const abstraction::Triangulation& t,
                                                    const hybrid::TerminalController& controller,
                                                    const CertificateOptions& options,
                                                    ControllerCertificate* out = nullptr);

/// Every controller of the abstraction: one exit controller per (triangle, interior edge) and
/// one terminal controller per triangle, in triangle order.
std::vector<ControllerUse> all_controllers(const abstraction::Triangulation& t);

/// The controllers a plan uses (hybrid::run_open_loop): the exit controller of each step
/// towards the next, the terminal controller of a halting plan's goal and of every U-turn
/// triangle (entered and left by the same edge); deduplicated, in order of first use.
std::vector<ControllerUse> plan_controllers(const abstraction::Triangulation& t,
                                            const planning::Plan& plan);

struct CertificateReport {
  std::size_t exit_controllers = 0;
  std::size_t terminal_controllers = 0;
  std::size_t numerical_runs = 0;
  bool observation_preserving = true;
  std::vector<ControllerCertificate> certificates;  ///< one per controller checked, in order
  std::vector<Violation> violations;                ///< every failure, in controller order
  /// The weakest margins over all certificates (the figures a user quotes).
  double min_invariance_margin = 0;
  double min_input_margin = 0;
  double min_flow_margin = 0;
  double min_exit_speed = 0;
  double max_exit_time_bound = 0;
  double seconds = 0;
  bool ok() const { return violations.empty(); }
};

/// Builds each controller with options.controllers (a construction failure is a Geometry or
/// ExitSpeed violation, not an exception), checks it algebraically and, when
/// options.numerical, by simulation; checks observation preservation of `t` against `w`.
/// Throws std::invalid_argument for a use naming a triangle out of range or a successor that is
/// not a neighbour.
CertificateReport check_controllers(const abstraction::Triangulation& t,
                                    const abstraction::Workspace& w,
                                    std::span<const ControllerUse> uses,
                                    const CertificateOptions& options = {});

/// The report as JSON text (docs/verify.md): counts, weakest margins, observation
/// preservation, and every violation {triangle, exit_edge, condition, vertex, edge, value,
/// bound, message}; with `certificates` also one object per controller.
std::string report_json(const CertificateReport& report, bool certificates = false);

/// The report for people: counts, weakest margins, then one line per violation.
std::string report_text(const CertificateReport& report);

}  // namespace tlmp::verify
