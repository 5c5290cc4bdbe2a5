// The CVODE simulator (see simulator.hpp and docs/hybrid.md "Simulator"). One CVODE instance
// (Adams–Moulton, Newton iteration with a dense linear solver and the exact Jacobian F) is
// created with the simulator and re-initialised at every run start and every followed
// crossing; the root functions are the barycentric coordinates of the current triangle,
// watched only while decreasing, so a crossing is an exact event (time, point, edge).

#include "tlmp/hybrid/simulator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_types.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tlmp::hybrid {

namespace {

static_assert(std::is_same_v<sunrealtype, double>, "tlmp needs SUNDIALS built with double");

/// A start point may lie this far outside its triangle, in barycentric units (points found by
/// root finding lie within ~1e-15 of the edge they were found on).
constexpr double kOutsideTolerance = 1e-9;

/// Two times closer than this (relative to max(1, |t|)) are the same instant: no integration
/// between them, and one sample for both.
constexpr double kSameTime = 1e-12;

/// An output point this close to t_end (in units of output_dt) is t_end itself, so that
/// rounding in t0 + k·output_dt does not add a sliver sample just before the end.
constexpr double kEndSnap = 1e-9;

/// Hang guard: CVode calls plus zero-time crossings per run, per allowed step.
constexpr std::size_t kIterationsPerStep = 64;
constexpr std::size_t kIterationSlack = 1024;
/// At most this many crossings at one instant (a walk around a vertex's fan) before the run is
/// declared stuck.
constexpr std::size_t kMaxCrossingsAtOneInstant = 1024;
/// A start on an edge leaves through it at once only when the velocity makes at least this
/// sine with the edge (a tangent flow is left to root finding).
constexpr double kTangentSine = 1e-12;
/// max_steps beyond this are taken as this (so that the step and iteration counts fit a long).
constexpr std::size_t kMaxStepsCap = std::size_t{1} << 40;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

std::string describe(const Point& x) {
  std::ostringstream out;
  out.precision(17);
  out << '(' << x.x() << ", " << x.y() << ')';
  return out.str();
}

std::string describe_time(double t) {
  std::ostringstream out;
  out.precision(17);
  out << t;
  return out.str();
}

bool same_time(double a, double b) {
  return std::abs(a - b) <= kSameTime * std::max({1.0, std::abs(a), std::abs(b)});
}

/// The barycentric coordinates of one triangle as affine functions,
/// λ_i(x) = (e_i × (x − v_{i+1})) / (2·area) with e_i = v_{i+2} − v_{i+1}: 1 at vertex i, 0 on
/// edge i, positive inside. Evaluated relative to a vertex of the edge, so that they stay
/// accurate far from the origin.
struct Barycentric {
  std::array<Point, 3> base;
  std::array<Eigen::Vector2d, 3> along;
  double inverse_twice_area = 0;

  double coordinate(int i, const Point& x) const {
    return cross(along[i], x - base[i]) * inverse_twice_area;
  }
  /// dλ_i/dt along the velocity v.
  double rate(int i, const Eigen::Vector2d& v) const {
    return cross(along[i], v) * inverse_twice_area;
  }
};

Barycentric barycentric_of(const abstraction::Triangulation& t, TriangleId q) {
  const abstraction::Triangle& tri = t.triangle(q);
  std::array<Point, 3> v;
  for (int i = 0; i < 3; ++i) v[i] = t.vertices()[tri.vertex[i]];
  Barycentric b;
  for (int i = 0; i < 3; ++i) {
    b.base[i] = v[(i + 1) % 3];
    b.along[i] = v[(i + 2) % 3] - v[(i + 1) % 3];
  }
  b.inverse_twice_area = 1 / cross(v[1] - v[0], v[2] - v[0]);
  return b;
}

/// A wall crossing found by root finding lies on the wall up to the integration error, often
/// an ulp or more outside the free space. The robot stops there, so the point is moved onto the
/// closed triangle: the closest point of the wall's segment, then, while exact point location
/// still says Outside, a little towards the centroid. (Found by the continuous-semantics
/// checker of the verify module: sampled runs that "left the free space" by 1e-15.)
Point onto_closed_triangle(const abstraction::Triangulation& t, TriangleId q, int edge, const Point& x) {
  const abstraction::Triangle& tri = t.triangle(q);
  const Point& a = t.vertices()[tri.vertex[(edge + 1) % 3]];
  const Point& b = t.vertices()[tri.vertex[(edge + 2) % 3]];
  const Point d = b - a;
  const double s = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  Point y = a + s * d;
  for (double step = 1e-12; t.locate(y).kind == abstraction::Location::Kind::Outside && step <= 1; step *= 4) {
    y = (1 - step) * (a + s * d) + step * tri.centroid;
  }
  return y;
}

/// The CVODE name of a return flag (CVodeGetReturnFlagName allocates it).
std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  if (name == nullptr) return "flag " + std::to_string(flag);
  std::string result(name);
  std::free(name);
  return result;
}

bool finite(const Point& x) { return std::isfinite(x.x()) && std::isfinite(x.y()); }

void validate(const SimulatorOptions& o) {
  if (!(o.output_dt > 0) || !std::isfinite(o.output_dt))
    throw std::invalid_argument("SimulatorOptions: output_dt must be positive and finite, got " +
                                describe_time(o.output_dt));
  if (!(o.rtol > 0) || !std::isfinite(o.rtol))
    throw std::invalid_argument("SimulatorOptions: rtol must be positive and finite, got " +
                                describe_time(o.rtol));
  if (!(o.atol > 0) || !std::isfinite(o.atol))
    throw std::invalid_argument("SimulatorOptions: atol must be positive and finite, got " +
                                describe_time(o.atol));
  if (o.max_steps == 0) throw std::invalid_argument("SimulatorOptions: max_steps must be >= 1");
  if (!(o.halt_speed >= 0) || !std::isfinite(o.halt_speed))
    throw std::invalid_argument("SimulatorOptions: halt_speed must be >= 0 and finite, got " +
                                describe_time(o.halt_speed));
}

/// The output grid t0 + k·output_dt, ending exactly at t_end.
class OutputGrid {
 public:
  OutputGrid(double t0, double t_end, double dt) : t0_(t0), t_end_(t_end), dt_(dt) {}
  double next() const {
    const double t = t0_ + static_cast<double>(k_) * dt_;
    return t >= t_end_ - kEndSnap * dt_ ? t_end_ : t;
  }
  void advance() { ++k_; }

 private:
  double t0_, t_end_, dt_;
  std::size_t k_ = 1;
};

/// Appends samples: an output point at the instant of the previous sample is dropped, a
/// crossing at that instant replaces it (the crossing point is the exact one).
class SampleLog {
 public:
  explicit SampleLog(std::vector<Sample>* samples) : samples_(samples) {}
  void start(double t, const Point& x) {
    if (samples_ != nullptr && samples_->empty()) samples_->push_back({t, x});
  }
  void output(double t, const Point& x) {
    if (samples_ == nullptr) return;
    if (!samples_->empty() && same_time(samples_->back().t, t)) return;
    samples_->push_back({t, x});
  }
  void crossing(double t, const Point& x) {
    if (samples_ == nullptr) return;
    if (!samples_->empty() && same_time(samples_->back().t, t) && samples_->back().t <= t) {
      samples_->back() = {t, x};
      return;
    }
    samples_->push_back({t, x});
  }

 private:
  std::vector<Sample>* samples_;
};

}  // namespace

struct Simulator::Impl {
  const abstraction::Triangulation& triangulation;
  SimulatorOptions options;
  SimulatorStats stats;

  SUNContext context = nullptr;
  N_Vector state = nullptr;
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  void* cvode = nullptr;

  // What the CVODE callbacks read: the field and the current triangle's coordinates.
  AffineField field;
  Barycentric coordinates;
  // The last message CVODE reported through the error handler (instead of stderr).
  std::string last_message;
  // Steps of the current run in segments already closed by a re-initialisation.
  std::size_t run_steps = 0;
  bool segment_open = false;

  Impl(const abstraction::Triangulation& t, const SimulatorOptions& o);
  ~Impl();
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void release();
  void check_setup(int flag, const char* call);
  void restart(double t, const Point& x, double t_end);
  void close_segment();
  long segment_steps() const;
  [[noreturn]] void fail_cvode(int flag, double t, const Point& x, TriangleId q);
  [[noreturn]] void fail_step_limit(double t, const Point& x, TriangleId q) const;

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data);
  static int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data);
  static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user_data,
                 N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);
  static void error_handler(int error_code, const char* module, const char* function, char* msg,
                            void* user_data);
};

namespace {

Point point_of(N_Vector y) {
  const sunrealtype* d = N_VGetArrayPointer(y);
  return {d[0], d[1]};
}

void set_point(N_Vector y, const Point& x) {
  sunrealtype* d = N_VGetArrayPointer(y);
  d[0] = x.x();
  d[1] = x.y();
}

}  // namespace

int Simulator::Impl::rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  const Impl& self = *static_cast<const Impl*>(user_data);
  const Point u = self.field(point_of(y));
  set_point(ydot, u);
  // A non-finite velocity is recoverable: CVODE retries with a smaller step, then fails.
  return finite(u) ? 0 : 1;
}

int Simulator::Impl::roots(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* user_data) {
  const Impl& self = *static_cast<const Impl*>(user_data);
  const Point x = point_of(y);
  for (int i = 0; i < 3; ++i) g[i] = self.coordinates.coordinate(i, x);
  return 0;
}

int Simulator::Impl::jac(sunrealtype /*t*/, N_Vector /*y*/, N_Vector /*fy*/, SUNMatrix J,
                         void* user_data, N_Vector, N_Vector, N_Vector) {
  const Impl& self = *static_cast<const Impl*>(user_data);
  for (sunindextype i = 0; i < 2; ++i)
    for (sunindextype j = 0; j < 2; ++j) SM_ELEMENT_D(J, i, j) = self.field.F(i, j);
  return 0;
}

void Simulator::Impl::error_handler(int /*error_code*/, const char* module, const char* function,
                                    char* msg, void* user_data) {
  Impl& self = *static_cast<Impl*>(user_data);
  self.last_message = std::string(module ? module : "CVODE") + "::" +
                      (function ? function : "?") + ": " + (msg ? msg : "");
}

Simulator::Impl::Impl(const abstraction::Triangulation& t, const SimulatorOptions& o)
    : triangulation(t), options(o) {
  validate(options);
  try {
    if (SUNContext_Create(nullptr, &context) != 0 || context == nullptr) throw std::bad_alloc();
    state = N_VNew_Serial(2, context);
    if (state == nullptr) throw std::bad_alloc();
    N_VConst(0, state);
    cvode = CVodeCreate(CV_ADAMS, context);
    if (cvode == nullptr) throw std::bad_alloc();
    // First, so that no later message reaches stderr.
    check_setup(CVodeSetErrHandlerFn(cvode, &Impl::error_handler, this), "CVodeSetErrHandlerFn");
    check_setup(CVodeInit(cvode, &Impl::rhs, 0, state), "CVodeInit");
    check_setup(CVodeSetUserData(cvode, this), "CVodeSetUserData");
    check_setup(CVodeSStolerances(cvode, options.rtol, options.atol), "CVodeSStolerances");
    check_setup(CVodeRootInit(cvode, 3, &Impl::roots), "CVodeRootInit");
    check_setup(CVodeSetNoInactiveRootWarn(cvode), "CVodeSetNoInactiveRootWarn");
    jacobian = SUNDenseMatrix(2, 2, context);
    if (jacobian == nullptr) throw std::bad_alloc();
    linear_solver = SUNLinSol_Dense(state, jacobian, context);
    if (linear_solver == nullptr) throw std::bad_alloc();
    check_setup(CVodeSetLinearSolver(cvode, linear_solver, jacobian), "CVodeSetLinearSolver");
    check_setup(CVodeSetJacFn(cvode, &Impl::jac), "CVodeSetJacFn");
  } catch (...) {
    release();
    throw;
  }
}

Simulator::Impl::~Impl() { release(); }

void Simulator::Impl::release() {
  if (cvode != nullptr) CVodeFree(&cvode);
  if (linear_solver != nullptr) SUNLinSolFree(linear_solver);
  if (jacobian != nullptr) SUNMatDestroy(jacobian);
  if (state != nullptr) N_VDestroy(state);
  if (context != nullptr) SUNContext_Free(&context);
  cvode = nullptr;
  linear_solver = nullptr;
  jacobian = nullptr;
  state = nullptr;
  context = nullptr;
}

void Simulator::Impl::check_setup(int flag, const char* call) {
  if (flag < 0)
    throw SimulationError(std::string("CVODE setup failed: ") + call + " returned " +
                          flag_name(flag) + (last_message.empty() ? "" : " (" + last_message + ")"));
}

long Simulator::Impl::segment_steps() const {
  long n = 0;
  if (segment_open) CVodeGetNumSteps(cvode, &n);
  return n;
}

/// Adds the counters of the segment since the last (re-)initialisation to the statistics
/// (CVodeReInit resets them).
void Simulator::Impl::close_segment() {
  if (!segment_open) return;
  long steps = 0, rhs_evaluations = 0, root_evaluations = 0;
  CVodeGetNumSteps(cvode, &steps);
  CVodeGetNumRhsEvals(cvode, &rhs_evaluations);
  CVodeGetNumGEvals(cvode, &root_evaluations);
  stats.steps += static_cast<std::size_t>(steps);
  stats.rhs_evaluations += static_cast<std::size_t>(rhs_evaluations);
  stats.root_evaluations += static_cast<std::size_t>(root_evaluations);
  run_steps += static_cast<std::size_t>(steps);
  segment_open = false;
}

/// Re-initialises CVODE at (t, x) for the current field and triangle coordinates.
void Simulator::Impl::restart(double t, const Point& x, double t_end) {
  close_segment();
  last_message.clear();
  set_point(state, x);
  check_setup(CVodeReInit(cvode, t, state), "CVodeReInit");
  segment_open = true;
  // Only decreasing coordinates: leaving the triangle. The edge just entered starts at λ ≈ 0
  // and increases, so it does not fire again.
  int direction[3] = {-1, -1, -1};
  check_setup(CVodeSetRootDirection(cvode, direction), "CVodeSetRootDirection");
  // Never step past t_end (an infinite t_end: the largest finite time, i.e. no stop).
  const double stop = std::isfinite(t_end) ? t_end : std::numeric_limits<double>::max();
  check_setup(CVodeSetStopTime(cvode, stop), "CVodeSetStopTime");
}

void Simulator::Impl::fail_cvode(int flag, double t, const Point& x, TriangleId q) {
  std::string message = "CVODE failed with " + flag_name(flag) + " at t = " + describe_time(t) +
                        ", x = " + describe(x) + ", in triangle " + std::to_string(q.value());
  if (!last_message.empty()) message += ": " + last_message;
  throw SimulationError(message);
}

void Simulator::Impl::fail_step_limit(double t, const Point& x, TriangleId q) const {
  throw SimulationError("simulation step limit reached (max_steps = " +
                        std::to_string(options.max_steps) + " per run) at t = " +
                        describe_time(t) + ", x = " + describe(x) + ", in triangle " +
                        std::to_string(q.value()));
}

namespace {

/// The edge through which the field leaves q immediately from x: λ_j(x) ≤ 0 (x on or just
/// beyond edge j) and λ_j decreasing at an angle to the edge above kTangentSine. Root finding
/// cannot see these (no sign change to find). `entered` is the edge just crossed into q at this
/// instant: the same continuous field cannot leave through it again (only rounding of a
/// tangent flow could say so), so it is skipped. Among several (x at a vertex) the
/// fastest-leaving one.
std::optional<int> immediate_exit(const Barycentric& b, const Point& x, const Point& velocity,
                                  std::optional<int> entered) {
  std::optional<int> best;
  double best_sine = -kTangentSine;
  for (int j = 0; j < 3; ++j) {
    if (j == entered || b.coordinate(j, x) > 0) continue;
    // sin of the angle between the velocity and the edge, negative when leaving.
    const double scale = b.along[j].norm() * velocity.norm();
    const double sine = scale > 0 ? cross(b.along[j], velocity) / scale : 0;
    if (sine < best_sine) {
      best = j;
      best_sine = sine;
    }
  }
  return best;
}

/// The edge of q across which its neighbour is `from`.
std::optional<int> edge_towards(const abstraction::Triangle& q, TriangleId from) {
  for (int j = 0; j < 3; ++j)
    if (q.neighbour[j] == from) return j;
  return std::nullopt;
}

/// The edge whose root CVODE reported; at a vertex, the one farthest beyond.
int reported_edge(void* cvode, const Barycentric& b, const Point& x) {
  int found[3] = {0, 0, 0};
  CVodeGetRootInfo(cvode, found);
  std::optional<int> edge;
  for (int j = 0; j < 3; ++j)
    if (found[j] != 0 && (!edge || b.coordinate(j, x) < b.coordinate(*edge, x))) edge = j;
  // CVODE reports a root only with some entry set; fall back to the smallest coordinate.
  if (!edge) {
    edge = 0;
    for (int j = 1; j < 3; ++j)
      if (b.coordinate(j, x) < b.coordinate(*edge, x)) edge = j;
  }
  return *edge;
}

void validate_run(const abstraction::Triangulation& t, const AffineField& field, double t0,
                  const Point& x0, TriangleId q, double t_end) {
  if (!std::isfinite(t0))
    throw std::invalid_argument("Simulator::run: t0 must be finite, got " + describe_time(t0));
  if (std::isnan(t_end) || t_end < t0)
    throw std::invalid_argument("Simulator::run: t_end = " + describe_time(t_end) +
                                " is before t0 = " + describe_time(t0));
  if (!finite(x0))
    throw std::invalid_argument("Simulator::run: start point " + describe(x0) +
                                " is not finite");
  if (!field.F.allFinite() || !field.g.allFinite())
    throw std::invalid_argument("Simulator::run: the field has non-finite coefficients");
  if (q.index() >= t.num_triangles())
    throw std::invalid_argument("Simulator::run: triangle " + std::to_string(q.value()) +
                                " does not exist (" + std::to_string(t.num_triangles()) +
                                " triangles)");
}

void check_start_inside(const Barycentric& b, const Point& x0, TriangleId q) {
  for (int j = 0; j < 3; ++j) {
    const double lambda = b.coordinate(j, x0);
    if (lambda < -kOutsideTolerance) {
      std::ostringstream out;
      out.precision(3);
      out << "Simulator::run: start point " << describe(x0) << " is outside triangle "
          << q.value() << " (barycentric coordinate " << j << " is " << lambda << ")";
      throw std::invalid_argument(out.str());
    }
  }
}

}  // namespace

Simulator::Simulator(const abstraction::Triangulation& t, const SimulatorOptions& options)
    : impl_(std::make_unique<Impl>(t, options)) {}

Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

const SimulatorStats& Simulator::stats() const {
  if (!impl_) throw std::logic_error("Simulator::stats on a moved-from simulator");
  return impl_->stats;
}

const SimulatorOptions& Simulator::options() const {
  if (!impl_) throw std::logic_error("Simulator::options on a moved-from simulator");
  return impl_->options;
}

RunResult Simulator::run(const AffineField& field, double t0, const Point& x0, TriangleId q,
                         double t_end, bool stop_at_crossing, std::vector<Sample>* samples) {
  if (!impl_) throw std::logic_error("Simulator::run on a moved-from simulator");
  Impl& s = *impl_;
  validate_run(s.triangulation, field, t0, x0, q, t_end);
  s.field = field;
  s.coordinates = barycentric_of(s.triangulation, q);
  check_start_inside(s.coordinates, x0, q);

  // Counters are added to the statistics however the run ends.
  struct CloseSegment {
    Impl& s;
    ~CloseSegment() { s.close_segment(); }
  } close_on_exit{s};
  s.close_segment();
  s.run_steps = 0;

  RunResult result;
  result.t = t0;
  result.x = x0;
  result.triangle = q;
  SampleLog log(samples);
  log.start(t0, x0);

  const double halt = s.options.halt_speed;
  if (field(x0).norm() < halt) {
    result.reason = StopReason::Converged;
    return result;
  }

  OutputGrid grid(t0, t_end, s.options.output_dt);
  const std::size_t max_steps = std::min<std::size_t>(s.options.max_steps, kMaxStepsCap);
  const std::size_t max_iterations = max_steps * kIterationsPerStep + kIterationSlack;
  std::size_t iterations = 0;
  std::size_t crossings_now = 0;  // consecutive crossings at the current instant
  double t = t0;
  Point x = x0;

  // Records a crossing of edge `edge` of the current triangle at (t, x); whether the run goes
  // on into the neighbour.
  const auto cross_edge = [&](int edge) {
    const abstraction::Triangle& tri = s.triangulation.triangle(result.triangle);
    if (tri.edge_kind[edge] != abstraction::EdgeKind::Interior) {
      x = onto_closed_triangle(s.triangulation, result.triangle, edge, x);
    }
    Crossing c;
    c.t = t;
    c.x = x;
    c.from = result.triangle;
    c.edge = edge;
    c.to = tri.edge_kind[edge] == abstraction::EdgeKind::Interior ? tri.neighbour[edge]
                                                                   : std::nullopt;
    result.crossings.push_back(c);
    ++s.stats.crossings;
    log.crossing(t, x);
    result.t = t;
    result.x = x;
    if (!c.to) {
      result.reason = StopReason::HitWall;
      return false;
    }
    result.triangle = *c.to;
    s.coordinates = barycentric_of(s.triangulation, result.triangle);
    if (stop_at_crossing) {
      result.reason = StopReason::Crossed;
      return false;
    }
    return true;
  };

  for (;;) {
    // (t, x) is a start: of the run, or just across a followed crossing.
    if (++iterations > max_iterations) s.fail_step_limit(t, x, result.triangle);
    std::optional<int> entered;
    if (!result.crossings.empty() && result.crossings.back().t == t)
      entered = edge_towards(s.triangulation.triangle(result.triangle), result.crossings.back().from);
    if (const auto edge = immediate_exit(s.coordinates, x, field(x), entered)) {
      if (++crossings_now > kMaxCrossingsAtOneInstant)
        throw SimulationError("simulation stuck: more than " +
                              std::to_string(kMaxCrossingsAtOneInstant) +
                              " edge crossings at t = " + describe_time(t) + ", x = " +
                              describe(x) + ", last in triangle " +
                              std::to_string(result.triangle.value()));
      if (!cross_edge(*edge)) return result;
      continue;
    }
    crossings_now = 0;
    s.restart(t, x, t_end);
    bool crossed = false;
    while (!crossed) {
      const double t_out = grid.next();
      if (!same_time(t_out, t)) {
        if (++iterations > max_iterations) s.fail_step_limit(t, x, result.triangle);
        const long used = static_cast<long>(s.run_steps) + s.segment_steps();
        const long budget = static_cast<long>(max_steps) - used;
        if (budget <= 0) s.fail_step_limit(t, x, result.triangle);
        s.check_setup(CVodeSetMaxNumSteps(s.cvode, budget), "CVodeSetMaxNumSteps");
        sunrealtype t_reached = t;
        const int flag = CVode(s.cvode, t_out, s.state, &t_reached, CV_NORMAL);
        t = t_reached;
        x = point_of(s.state);
        if (flag == CV_TOO_MUCH_WORK) s.fail_step_limit(t, x, result.triangle);
        if (flag < 0) s.fail_cvode(flag, t, x, result.triangle);
        if (flag == CV_ROOT_RETURN) {
          if (!cross_edge(reported_edge(s.cvode, s.coordinates, x))) return result;
          crossed = true;
          continue;
        }
      }
      // At the output point t_out.
      t = t_out;
      log.output(t, x);
      result.t = t;
      result.x = x;
      if (field(x).norm() < halt) {
        result.reason = StopReason::Converged;
        return result;
      }
      if (t_out >= t_end) {
        result.reason = StopReason::ReachedTime;
        return result;
      }
      grid.advance();
    }
  }
}

}  // namespace tlmp::hybrid
