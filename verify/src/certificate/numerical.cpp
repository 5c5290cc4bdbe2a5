// The numerical half of the controller certificate (certificate.hpp, docs/verify.md
// "Controller certificate"): the controller's field integrated with the hybrid::Simulator
// (SUNDIALS CVODE with exact crossings by root finding) from vertices, edge points and random
// interior points, confirming the exit through the exit edge within h0/δ and the convergence
// of the terminal controller.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "common.hpp"
#include "tlmp/hybrid/simulator.hpp"
#include "tlmp/verify/certificate.hpp"

namespace tlmp::verify {

using namespace detail;

namespace {

namespace ab = tlmp::abstraction;
namespace hy = tlmp::hybrid;

/// Without a finite exit-time bound (δ ≤ 0) the exit runs get this many diameter / u_max
/// seconds to leave: no bound is claimed, the runs only show whether and where they leave.
constexpr double kFallbackCrossings = 100;

/// Integration error allowance of the terminal distance check, in units of the simulator's
/// local error tolerance rtol |x*| + atol.
constexpr double kIntegrationErrorFactor = 100;

/// CVODE returns per numerical run (see run_options).
constexpr double kOutputsPerRun = 8;

/// Golden-ratio multiplier that spreads (triangle, edge) over the seed's bits.
constexpr std::uint64_t kSeedMix = 0x9E3779B97F4A7C15ULL;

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

}  // namespace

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

}  // namespace tlmp::verify
