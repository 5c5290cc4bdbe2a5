#pragma once
/// \file
/// Continuous simulation of x' = u(x) on the triangulated workspace with SUNDIALS CVODE (an
/// RAII wrapper; no SUNDIALS type here). The three barycentric coordinates of the current
/// triangle are CVODE's root functions, so edge crossings are found by root finding — time,
/// point and edge — not by sampling. Dense output at a configurable step.

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/hybrid/controller.hpp"

namespace tlmp::hybrid {

struct Sample {
  double t = 0;
  Point x = Point::Zero();
};

/// An edge crossing found by root finding: at time t the robot at x leaves `from` across its
/// edge `edge` into `to` (nothing when the edge is a wall: boundary or hole).
struct Crossing {
  double t = 0;
  Point x = Point::Zero();
  TriangleId from;
  int edge = 0;
  std::optional<TriangleId> to;
};

struct SimulatorOptions {
  double output_dt = 0.05;      ///< dense-output step of the samples
  double rtol = 1e-10;
  double atol = 1e-12;
  std::size_t max_steps = 1'000'000;  ///< per run(): beyond it SimulationError
  /// run() stops with Converged when |u(x)| falls below this (the terminal controller has
  /// halted the robot, up to numerics).
  double halt_speed = 1e-6;
};

/// CVODE failure or step limit; the message says which and where (time, point, triangle).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimulatorStats {
  std::size_t steps = 0;
  std::size_t rhs_evaluations = 0;
  std::size_t root_evaluations = 0;
  std::size_t crossings = 0;
};

enum class StopReason {
  Crossed,      ///< crossed an edge into a neighbour (stop_at_crossing)
  ReachedTime,  ///< reached t_end
  HitWall,      ///< reached a boundary or hole edge (the robot stops there)
  Converged,    ///< |u(x)| < halt_speed
};

struct RunResult {
  StopReason reason = StopReason::ReachedTime;
  double t = 0;
  Point x = Point::Zero();
  TriangleId triangle;                 ///< the triangle x is in at the end
  std::vector<Crossing> crossings;     ///< in time order
};

/// One CVODE instance reused (re-initialised) across runs and triangles.
class Simulator {
 public:
  /// `t` must outlive the simulator.
  explicit Simulator(const abstraction::Triangulation& t, const SimulatorOptions& options = {});
  ~Simulator();
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;

  /// Integrates x' = field(x) from x0 (in triangle q, or on its boundary) at time t0 until
  /// t_end. Crossings into neighbours are followed (the same field goes on acting, as when a
  /// sampled supervisor has not yet noticed), or end the run when stop_at_crossing. A crossing
  /// of a wall ends the run (HitWall). Samples every output_dt, at every crossing and at the
  /// end are appended to `samples` when given (the start point too, if samples is empty).
  RunResult run(const AffineField& field, double t0, const Point& x0, TriangleId q, double t_end,
                bool stop_at_crossing, std::vector<Sample>* samples = nullptr);

  const SimulatorStats& stats() const;
  const SimulatorOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tlmp::hybrid
