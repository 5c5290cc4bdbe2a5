// ompl_ltl: OMPL's LTL planner (ompl::control::LTLPlanner, Debian libompl-dev 1.5) side by side
// with tlmp on the same worlds, the same cells and the same co-safe specifications
// (docs/peers-ompl.md).
//
//   ompl_ltl [--world FILE]... [--seeds N] [--time-limit S] [--csv FILE]
//            [--specs coverage,sequence] [--n K] [--cost hops|length] [--step DT] [--max-steps M]
//
// Both planners see the robot of the paper (Sec. II): the single integrator x' = u with
// |u| <= 1 in the free space. Both see the same cells: tlmp's triangulation (Sec. III) is given
// to OMPL as its PropositionalDecomposition (triangles are regions, neighbours across interior
// edges, a triangle's label set is its World), because Debian's OMPL has no Triangle extension.
// Specifications: coverage F p1 & … & F pn (the paper's Example 1) and sequence
// F(p1 & F(p2 & … F pn)), given to OMPL as its own Automaton::CoverageAutomaton and
// SequenceAutomaton and to tlmp as formulas.
//
// Per world, specification and seed 1..N: OMPL's LTLPlanner until its first satisfying
// trajectory or the time limit; tlmp's translation + product + plan (a certified discrete plan,
// Sec. V) and its event-driven closed loop (Algorithm 3), which is deterministic (the seeds only
// vary OMPL; tlmp is repeated N times for its timing medians). Every OMPL solution is checked
// independently on tlmp's triangulation: the label word of its states, and of the exact
// straight segments between them (which must stay in the free space), must satisfy the tlmp
// formula by logic::evaluate. Prints Markdown tables; --csv writes one row per run.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <boost/graph/adjacency_list.hpp>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/planners/ltl/Automaton.h>
#include <ompl/control/planners/ltl/LTLPlanner.h>
#include <ompl/control/planners/ltl/LTLProblemDefinition.h>
#include <ompl/control/planners/ltl/LTLSpaceInformation.h>
#include <ompl/control/planners/ltl/ProductGraph.h>
#include <ompl/control/planners/ltl/PropositionalDecomposition.h>
#include <ompl/control/planners/ltl/World.h>
#include <ompl/control/planners/syclop/Decomposition.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/hybrid/supervisor.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/semantics.hpp"
#include "tlmp/planning/plan.hpp"
#include "tlmp/planning/task.hpp"

#include "support/driver_options.hpp"

namespace {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace hy = tlmp::hybrid;
namespace lo = tlmp::logic;
namespace pl = tlmp::planning;
namespace ob = ompl::base;
namespace oc = ompl::control;
using Clock = std::chrono::steady_clock;

constexpr std::string_view kUsage = R"(usage: ompl_ltl [options]
  --world FILE       a world (repeatable; default: experiments/worlds/example1.json and office.json)
  --seeds N          OMPL runs per task, seeds 1..N (default 10; tlmp is repeated N times too)
  --time-limit S     OMPL's time limit per solve, in seconds (default 10)
  --csv FILE         also write one CSV row per run
  --specs LIST       comma-separated subset of coverage,sequence (default both)
  --n K              propositions: the world's first K regions (default min(4, regions))
  --cost MODEL       tlmp's cost model, hops (the paper's) or length (default hops)
  --step DT          OMPL's propagation step size in seconds (default 0.05)
  --max-steps M      OMPL's largest control duration in steps (default 20; the smallest is 1)
  --help             this text
)";

/// The robot's input bound |u| <= kUMax, for both planners (hybrid::ControllerOptions::u_max).
constexpr double kUMax = 1;

enum class Spec { Coverage, Sequence };

std::string_view spec_name(Spec s) { return s == Spec::Coverage ? "coverage" : "sequence"; }

struct Options {
  std::vector<std::string> worlds;
  std::size_t seeds = 10;
  double time_limit = 10;
  std::optional<std::string> csv;
  std::vector<Spec> specs{Spec::Coverage, Spec::Sequence};
  std::optional<std::size_t> n;
  pl::CostModel cost = pl::CostModel::Hops;
  double step = 0.05;
  unsigned max_steps = 20;
};

constexpr tlmp::experiments::Usage kDriver{"ompl_ltl", kUsage};

[[noreturn]] void usage_error(const std::string& message) { tlmp::experiments::usage_error(kDriver, message); }

double number(std::string_view option, const std::string& text) {
  return tlmp::experiments::number_option(kDriver, option, text);
}

std::size_t integer(std::string_view option, const std::string& text, double low, double high) {
  const double v = number(option, text);
  if (v != std::floor(v) || v < low || v > high) {
    std::ostringstream message;
    message << option << " '" << text << "': expected an integer in [" << low << ", " << high << "]";
    usage_error(message.str());
  }
  return static_cast<std::size_t>(v);
}

std::vector<Spec> parse_specs(const std::string& text) {
  std::vector<Spec> specs;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    Spec s;
    if (item == "coverage") {
      s = Spec::Coverage;
    } else if (item == "sequence") {
      s = Spec::Sequence;
    } else {
      usage_error("--specs: unknown specification '" + item + "' (expected coverage or sequence)");
    }
    if (std::find(specs.begin(), specs.end(), s) == specs.end()) specs.push_back(s);
  }
  if (specs.empty()) usage_error("--specs: expected at least one of coverage,sequence");
  return specs;
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(std::string(arg) + " needs a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (arg == "--world") {
      o.worlds.push_back(value());
    } else if (arg == "--seeds") {
      o.seeds = integer(arg, value(), 1, 100000);
    } else if (arg == "--time-limit") {
      o.time_limit = number(arg, value());
      if (!(o.time_limit > 0) || o.time_limit > 86400) usage_error("--time-limit: expected seconds in (0, 86400]");
    } else if (arg == "--csv") {
      o.csv = value();
    } else if (arg == "--specs") {
      o.specs = parse_specs(value());
    } else if (arg == "--n") {
      o.n = integer(arg, value(), 1, 16);
    } else if (arg == "--cost") {
      const std::string c = value();
      if (c == "hops") {
        o.cost = pl::CostModel::Hops;
      } else if (c == "length") {
        o.cost = pl::CostModel::Length;
      } else {
        usage_error("--cost '" + c + "': expected hops or length");
      }
    } else if (arg == "--step") {
      o.step = number(arg, value());
      if (!(o.step > 0) || o.step > 10) usage_error("--step: expected a step size in (0, 10] seconds");
    } else if (arg == "--max-steps") {
      o.max_steps = static_cast<unsigned>(integer(arg, value(), 1, 100000));
    } else {
      usage_error("unknown argument '" + std::string(arg) + "'");
    }
  }
  if (o.worlds.empty()) {
    o.worlds = {std::string(TLMP_WORLDS_DIR) + "/example1.json", std::string(TLMP_WORLDS_DIR) + "/office.json"};
  }
  return o;
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// ---------------------------------------------------------------------------------------------
// tlmp's triangulation as OMPL's decomposition

/// The triangles of a tlmp triangulation as an OMPL Decomposition of the plane (x, y): region
/// i is triangle i, its neighbours are the triangles across its interior edges (the FTS
/// transitions of Def. 2), a state lies in the triangle Triangulation::locate gives.
class TriangleDecomposition : public oc::Decomposition {
 public:
  /// `t` must outlive the decomposition.
  TriangleDecomposition(const ab::Triangulation& t, const ob::RealVectorBounds& bounds)
      : oc::Decomposition(2, bounds), t_(t) {}

  int getNumRegions() const override { return static_cast<int>(t_.num_triangles()); }

  double getRegionVolume(int rid) override { return t_.triangles().at(static_cast<std::size_t>(rid)).area; }

  int locateRegion(const ob::State* s) const override {
    std::vector<double> coord;
    project(s, coord);
    const ab::Location where = t_.locate(ab::Point(coord[0], coord[1]));
    return where.triangle ? static_cast<int>(where.triangle->value()) : -1;
  }

  void project(const ob::State* s, std::vector<double>& coord) const override {
    const auto* x = s->as<ob::RealVectorStateSpace::StateType>();
    coord.assign({x->values[0], x->values[1]});
  }

  void getNeighbors(int rid, std::vector<int>& neighbors) const override {
    neighbors.clear();
    for (const auto& n : t_.triangles().at(static_cast<std::size_t>(rid)).neighbour) {
      if (n) neighbors.push_back(static_cast<int>(n->value()));
    }
  }

  /// Uniform in the triangle (Syclop's use; LTLPlanner does not sample regions).
  void sampleFromRegion(int rid, ompl::RNG& rng, std::vector<double>& coord) const override {
    const ab::Triangle& tri = t_.triangles().at(static_cast<std::size_t>(rid));
    double a = rng.uniform01(), b = rng.uniform01();
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    const ab::Point& v0 = t_.vertices()[tri.vertex[0]];
    const ab::Point p = v0 + a * (t_.vertices()[tri.vertex[1]] - v0) + b * (t_.vertices()[tri.vertex[2]] - v0);
    coord.assign({p.x(), p.y()});
  }

  void sampleFullState(const ob::StateSamplerPtr& sampler, const std::vector<double>& coord,
                       ob::State* s) const override {
    sampler->sampleUniform(s);
    auto* x = s->as<ob::RealVectorStateSpace::StateType>();
    x->values[0] = coord[0];
    x->values[1] = coord[1];
  }

 private:
  const ab::Triangulation& t_;
};

/// The propositions p_0..p_{n-1} of the specification over the triangle decomposition: the
/// World of a triangle assigns every proposition, true iff its region is in the triangle's
/// label set (observation preservation, Sec. III, makes that the label of the whole triangle).
/// Every proposition is assigned, false included: OMPL's automata loop on worlds that say
/// which propositions are false, and a world only satisfies a transition's world when it
/// assigns all of its propositions (World::satisfies).
class PropositionalTriangles : public oc::PropositionalDecomposition {
 public:
  /// `regions[i]` is the tlmp region index of proposition i.
  PropositionalTriangles(const std::shared_ptr<TriangleDecomposition>& cells, const ab::Triangulation& t,
                         const std::vector<std::uint32_t>& regions)
      : oc::PropositionalDecomposition(cells), num_props_(static_cast<int>(regions.size())),
        outside_(static_cast<unsigned>(regions.size())) {
    for (const auto& set : t.label_sets()) {
      oc::World w(static_cast<unsigned>(regions.size()));
      for (std::size_t i = 0; i < regions.size(); ++i) {
        w[static_cast<unsigned>(i)] = std::find(set.begin(), set.end(), regions[i]) != set.end();
      }
      world_of_label_.push_back(w);
    }
    for (std::size_t i = 0; i < regions.size(); ++i) outside_[static_cast<unsigned>(i)] = false;
    for (const ab::Triangle& tri : t.triangles()) label_.push_back(tri.label);
  }

  /// LTLSpaceInformation's propagator asks for the world of a propagated state before its
  /// validity is checked, so a state outside the free space (region -1) must have one too: it
  /// is rejected right after by the validity checker, whatever the automaton made of it.
  oc::World worldAtRegion(int rid) override {
    if (rid < 0 || static_cast<std::size_t>(rid) >= label_.size()) return outside_;
    return world_of_label_[label_[static_cast<std::size_t>(rid)]];
  }

  int getNumProps() const override { return num_props_; }

 private:
  int num_props_;
  std::vector<oc::World> world_of_label_;
  std::vector<std::uint32_t> label_;
  oc::World outside_;
};

/// OMPL's ProductGraph with its size exposed (the graph is a protected member).
class CountedProductGraph : public oc::ProductGraph {
 public:
  using oc::ProductGraph::ProductGraph;
  std::size_t num_states() const { return boost::num_vertices(graph_); }
};

// ---------------------------------------------------------------------------------------------
// The independent check of a path on tlmp's triangulation

/// The label word of a finite path: the label set of each triangle in turn (stutter removed,
/// LTL_-X being blind to it), the last one held forever (the robot stops where the path ends).
lo::LassoWord word_of(const ab::Triangulation& t, const std::vector<ab::TriangleId>& triangles) {
  lo::LassoWord w;
  for (const ab::TriangleId q : triangles) {
    const auto names = t.label_names(q);
    lo::Letter letter(names.begin(), names.end());
    if (w.prefix.empty() || w.prefix.back() != letter) w.prefix.push_back(std::move(letter));
  }
  if (w.prefix.empty()) w.prefix.push_back({});
  w.cycle.push_back(w.prefix.back());
  w.prefix.pop_back();
  return w;
}

/// The triangles a point sequence visits, by point location; nothing if a point is outside
/// the free space.
std::optional<std::vector<ab::TriangleId>> triangles_at(const ab::Triangulation& t,
                                                        const std::vector<ab::Point>& points) {
  std::vector<ab::TriangleId> out;
  for (const ab::Point& x : points) {
    const ab::Location where = t.locate(x);
    if (!where.triangle) return std::nullopt;
    out.push_back(*where.triangle);
  }
  return out;
}

double cross(const ab::Point& a, const ab::Point& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The triangles the straight segment a→b passes through, in order, walking from `start`
/// (which contains a) across the edges it leaves by; nothing if it leaves the free space
/// through a boundary or hole edge. A point on the segment is in a counter-clockwise triangle
/// iff it is left of (or on) all three edges; the side functions are affine along the
/// segment, so the exit is the least parameter at which one of them becomes negative.
std::optional<std::vector<ab::TriangleId>> walk_segment(const ab::Triangulation& t, ab::TriangleId start,
                                                        const ab::Point& a, const ab::Point& b,
                                                        double tolerance) {
  std::vector<ab::TriangleId> out{start};
  ab::TriangleId current = start;
  std::optional<ab::TriangleId> previous;
  double s_current = 0;
  for (std::size_t guard = 0; guard < 4 * t.num_triangles() + 16; ++guard) {
    const ab::Triangle& tri = t.triangle(current);
    std::optional<int> exit_edge;
    double exit_at = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const ab::Point& p = t.vertices()[tri.vertex[static_cast<std::size_t>((i + 1) % 3)]];
      const ab::Point& q = t.vertices()[tri.vertex[static_cast<std::size_t>((i + 2) % 3)]];
      const double side_a = cross(q - p, a - p), side_b = cross(q - p, b - p);
      if (side_b >= -tolerance * (q - p).norm()) continue;  // b is inside this edge's half-plane
      // Never go straight back across the edge just crossed (the side function is ~0 there).
      if (previous && tri.neighbour[static_cast<std::size_t>(i)] == previous && side_a <= side_b) continue;
      const double s = side_a <= 0 ? s_current : std::max(s_current, side_a / (side_a - side_b));
      const bool interior = tri.neighbour[static_cast<std::size_t>(i)].has_value();
      // Ties (the segment through a vertex) prefer an interior edge: touching a wall's end
      // vertex is not leaving the free space.
      if (s < exit_at - 1e-12 || (std::abs(s - exit_at) <= 1e-12 && interior && exit_edge &&
                                  !tri.neighbour[static_cast<std::size_t>(*exit_edge)])) {
        exit_at = s;
        exit_edge = i;
      }
    }
    if (!exit_edge) return out;  // b lies in the current triangle
    const auto next = tri.neighbour[static_cast<std::size_t>(*exit_edge)];
    if (!next) return std::nullopt;  // through a wall
    previous = current;
    current = *next;
    s_current = std::max(s_current, exit_at);
    out.push_back(current);
  }
  return std::nullopt;  // no progress: treat as a failed check rather than loop
}

struct PathCheck {
  bool states_valid = false;      ///< every state in the free space
  bool states_satisfy = false;    ///< the word of the states ⊨ φ
  bool segments_valid = false;    ///< every straight segment stays in the free space
  bool segments_satisfy = false;  ///< the word of the segments' triangles ⊨ φ
  /// For a segment that leaves the free space: which, and how much of it lies outside.
  std::string violation;
};

/// The length of the part of the segment a→b outside the free space, measured at the
/// midpoints of 1000 equal pieces (a confirmation of walk_segment's verdict by sampling).
double length_outside(const ab::Triangulation& t, const ab::Point& a, const ab::Point& b) {
  constexpr int kPieces = 1000;
  int outside = 0;
  for (int k = 0; k < kPieces; ++k) {
    const double s = (k + 0.5) / kPieces;
    outside += t.locate(a + s * (b - a)).kind == ab::Location::Kind::Outside ? 1 : 0;
  }
  return (b - a).norm() * outside / kPieces;
}

/// Checks a polyline path (straight segments between consecutive points) against φ on t.
PathCheck check_path(const ab::Triangulation& t, lo::Formula phi, const std::vector<ab::Point>& points,
                     double tolerance) {
  PathCheck c;
  const auto at = triangles_at(t, points);
  if (!at) return c;
  c.states_valid = true;
  c.states_satisfy = lo::evaluate(phi, word_of(t, *at));
  std::vector<ab::TriangleId> through{(*at)[0]};
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const auto walk = walk_segment(t, (*at)[i], points[i], points[i + 1], tolerance);
    if (!walk) {
      std::ostringstream v;
      v << "segment " << i << " (" << points[i].x() << ", " << points[i].y() << ") -> (" << points[i + 1].x()
        << ", " << points[i + 1].y() << ") crosses a wall, "
        << length_outside(t, points[i], points[i + 1]) << " of its " << (points[i + 1] - points[i]).norm()
        << " outside the free space";
      c.violation = v.str();
      return c;
    }
    through.insert(through.end(), walk->begin() + 1, walk->end());
    // The walk ends in the triangle containing the next point; location may pick another
    // triangle sharing that point's edge or vertex, which the next walk starts from.
    if (through.back() != (*at)[i + 1]) through.push_back((*at)[i + 1]);
  }
  c.segments_valid = true;
  c.segments_satisfy = lo::evaluate(phi, word_of(t, through));
  return c;
}

double polyline_length(const std::vector<ab::Point>& points) {
  double length = 0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) length += (points[i + 1] - points[i]).norm();
  return length;
}

// ---------------------------------------------------------------------------------------------
// One task: a world, a specification, the propositions

struct Task {
  std::string world_name;
  std::shared_ptr<const pl::Scene> scene;  ///< the world and Δ, shared by the world's tasks
  const ab::Triangulation* t = nullptr;    ///< &scene->triangulation
  ab::Point x0 = ab::Point::Zero();
  Spec spec = Spec::Coverage;
  std::vector<std::uint32_t> regions;  ///< tlmp region index of proposition i
  std::vector<std::string> props;      ///< its name
  lo::Formula phi = lo::Formula::tt();
  ob::RealVectorBounds bounds{2};
  std::shared_ptr<PropositionalTriangles> decomposition;
};

lo::Formula formula_for(Spec spec, const std::vector<std::string>& props) {
  if (spec == Spec::Coverage) {
    std::vector<lo::Formula> eventually;
    for (const auto& p : props) eventually.push_back(lo::Formula::F(lo::Formula::ap(p)));
    return lo::Formula::And(eventually);
  }
  lo::Formula f = lo::Formula::F(lo::Formula::ap(props.back()));
  for (std::size_t i = props.size() - 1; i-- > 0;) {
    f = lo::Formula::F(lo::Formula::And({lo::Formula::ap(props[i]), f}));
  }
  return f;
}

struct TlmpRun {
  bool planned = false;
  bool accepted = false;
  bool word_satisfies = false;  ///< the closed loop's observed word ⊨ φ
  bool samples_valid = false;   ///< every sample (and chord midpoint) in the free space
  bool samples_satisfy = false; ///< the label word of the samples and chord midpoints ⊨ φ
  double seconds_plan = 0;      ///< translate + Planner (product, SCCs, policy, plan)
  double seconds_trajectory = 0;
  double length = 0;
  double duration = 0;
  std::size_t buchi_states = 0;
  std::size_t product_states = 0;
  std::string diagnosis;
  std::string stop_reason;      ///< the closed loop's
};

TlmpRun run_tlmp(const Task& task, pl::CostModel cost) {
  TlmpRun r;
  const auto start = Clock::now();
  pl::TaskOptions options;
  options.plan.cost = cost;
  options.start = task.x0;
  const pl::Task planned(task.scene, task.phi, options);
  r.seconds_plan = seconds_since(start);
  const au::Buchi& b = planned.automaton();
  const pl::Planner& planner = planned.planner();
  const pl::Plan& plan = planned.plan();
  r.buchi_states = b.num_states();
  r.product_states = plan.stats.product_states;
  r.planned = plan.satisfiable;
  if (!plan.satisfiable) {
    r.diagnosis = plan.diagnosis ? plan.diagnosis->message : "no plan";
    return r;
  }
  const auto start_loop = Clock::now();
  const hy::ExecutionResult run = hy::run_closed_loop(*task.t, b, planner, task.x0);
  r.seconds_trajectory = seconds_since(start_loop);
  r.accepted = run.accepted;
  r.stop_reason = run.stop_reason;
  r.word_satisfies = lo::evaluate(task.phi, run.observed_word);
  std::vector<ab::Point> points;
  for (const hy::Sample& s : run.trajectory.samples) points.push_back(s.x);
  r.length = polyline_length(points);
  r.duration = run.trajectory.samples.empty() ? 0 : run.trajectory.samples.back().t;
  // The simulator samples every crossing, so between two consecutive samples the robot stays
  // in one (closed, convex) triangle, which holds the chord's midpoint: the samples and those
  // midpoints meet every triangle the trajectory visits, even one crossed in less than an
  // output step, whose two crossing samples lie on its edges (and may be located in the
  // neighbours).
  std::vector<ab::Point> with_midpoints;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) with_midpoints.push_back(0.5 * (points[i - 1] + points[i]));
    with_midpoints.push_back(points[i]);
  }
  const auto at = triangles_at(*task.t, with_midpoints);
  r.samples_valid = at.has_value();
  r.samples_satisfy = at && lo::evaluate(task.phi, word_of(*task.t, *at));
  return r;
}

struct OmplRun {
  bool solved = false;          ///< a satisfying trajectory within the time limit
  bool returned_solution = false;
  double seconds = 0;           ///< set-up + solve, to the first satisfying trajectory
  double length = 0;
  double duration = 0;          ///< sum of the control durations
  std::size_t path_states = 0;
  std::size_t tree_motions = 0;
  std::size_t product_states = 0;
  std::size_t automaton_states = 0;
  PathCheck check;
  /// The path without its last motion does not satisfy φ: LTLPlanner stops at the first
  /// motion that reaches acceptance, so this must hold; it also shows the check can say no.
  bool without_last_motion_rejected = false;
};

/// Seeds OMPL's process-wide seed generator. Every RNG OMPL creates afterwards (planner,
/// samplers) draws its seed from it; OMPL logs an error when it is re-seeded after RNGs were
/// made ("will not lead to deterministic sampling") but does re-seed it, which is all we need.
void seed_ompl(unsigned seed) {
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(seed);
  ompl::msg::setLogLevel(level);
}

OmplRun run_ompl(const Task& task, unsigned seed, const Options& o, double tolerance) {
  seed_ompl(seed);
  OmplRun r;
  const auto start = Clock::now();
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(task.bounds);
  auto controls = std::make_shared<oc::RealVectorControlSpace>(space, 2);
  ob::RealVectorBounds control_bounds(2);
  control_bounds.setLow(-kUMax);
  control_bounds.setHigh(kUMax);
  controls->setBounds(control_bounds);

  auto si = std::make_shared<oc::SpaceInformation>(space, controls);
  const ab::Triangulation& t = *task.t;
  si->setStateValidityChecker([&t](const ob::State* s) {
    const auto* x = s->as<ob::RealVectorStateSpace::StateType>();
    return t.locate(ab::Point(x->values[0], x->values[1])).kind != ab::Location::Kind::Outside;
  });
  // x' = u with |u| <= kUMax, integrated exactly: x + sat(u) · dt (the control space is the
  // box [-1, 1]^2; controls outside the disc are scaled onto it).
  si->setStatePropagator([](const ob::State* from, const oc::Control* control, double dt, ob::State* to) {
    const double* u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    const double speed = std::hypot(u[0], u[1]);
    const double scale = speed > kUMax ? kUMax / speed : 1.0;
    const auto* x = from->as<ob::RealVectorStateSpace::StateType>();
    auto* y = to->as<ob::RealVectorStateSpace::StateType>();
    y->values[0] = x->values[0] + scale * u[0] * dt;
    y->values[1] = x->values[1] + scale * u[1] * dt;
  });
  si->setPropagationStepSize(o.step);
  si->setMinMaxControlDuration(1, o.max_steps);

  std::vector<unsigned> props(task.props.size());
  for (unsigned i = 0; i < props.size(); ++i) props[i] = i;
  const oc::AutomatonPtr cosafety = task.spec == Spec::Coverage
                                        ? oc::Automaton::CoverageAutomaton(static_cast<unsigned>(props.size()), props)
                                        : oc::Automaton::SequenceAutomaton(static_cast<unsigned>(props.size()), props);
  r.automaton_states = cosafety->numStates();
  // The safety automaton accepts everything (the two-argument constructor).
  auto product = std::make_shared<CountedProductGraph>(task.decomposition, cosafety);
  auto ltlsi = std::make_shared<oc::LTLSpaceInformation>(si, product);
  auto pdef = std::make_shared<oc::LTLProblemDefinition>(ltlsi);
  ob::ScopedState<ob::RealVectorStateSpace> x0(space);
  x0->values[0] = task.x0.x();
  x0->values[1] = task.x0.y();
  pdef->addLowerStartState(x0.get());

  oc::LTLPlanner planner(ltlsi, product);
  planner.setProblemDefinition(pdef);
  // LTLPlanner::solve(ptc) hides base::Planner::solve(double): call the base's overload.
  const ob::PlannerStatus status = static_cast<ob::Planner&>(planner).solve(o.time_limit);
  r.seconds = seconds_since(start);
  r.returned_solution = status == ob::PlannerStatus::EXACT_SOLUTION;
  r.solved = r.returned_solution && r.seconds <= o.time_limit;
  r.product_states = product->num_states();
  std::vector<ob::State*> tree;
  planner.getTree(tree);
  r.tree_motions = tree.size();
  if (!r.returned_solution) return r;

  const auto path = std::static_pointer_cast<oc::PathControl>(pdef->getLowerSolutionPath());
  std::vector<ab::Point> points;
  // Each motion holds one control for a whole number of steps: the motion is the straight
  // segment between its end states, which interpolate() subdivides at the step size (the
  // states OMPL's automaton read).
  oc::PathControl stepped(*path);
  stepped.interpolate();
  for (std::size_t i = 0; i < stepped.getStateCount(); ++i) {
    const auto* x = stepped.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    points.emplace_back(x->values[0], x->values[1]);
  }
  r.path_states = points.size();
  r.length = polyline_length(points);
  for (std::size_t i = 0; i < path->getControlCount(); ++i) r.duration += path->getControlDuration(i);
  r.check = check_path(t, task.phi, points, tolerance);
  if (path->getControlCount() > 0) {
    // interpolate() splits the last motion into round(duration / step) steps, the states at
    // the end of `points`; its start state stays.
    const double last = path->getControlDuration(path->getControlCount() - 1);
    const auto steps = static_cast<std::size_t>(std::floor(0.5 + last / si->getPropagationStepSize()));
    if (steps < points.size()) {
      const std::vector<ab::Point> shorter(points.begin(), points.end() - static_cast<std::ptrdiff_t>(steps));
      const auto at = triangles_at(t, shorter);
      r.without_last_motion_rejected = at && !lo::evaluate(task.phi, word_of(t, *at));
    }
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// Statistics and output

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double maximum(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : *std::max_element(v.begin(), v.end());
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "—";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

/// Milliseconds with about three significant digits.
std::string ms(double seconds) {
  if (std::isnan(seconds)) return "—";
  const double v = 1000 * seconds;
  return fixed(v, v < 10 ? 2 : v < 100 ? 1 : 0);
}

/// A ratio with two significant digits below 10, none above.
std::string ratio(double v) { return std::isnan(v) ? "—" : fixed(v, v < 10 ? 2 : 0); }

std::string count_of(std::size_t k, std::size_t n) { return std::to_string(k) + "/" + std::to_string(n); }

struct TaskResult {
  const Task* task = nullptr;
  std::vector<TlmpRun> tlmp;
  std::vector<OmplRun> ompl;
};

void write_csv(std::ofstream& out, const std::string& file, const std::vector<TaskResult>& results,
               const Options& o) {
  out << "world,spec,n,seed,planner,solved,seconds,seconds_plan,seconds_trajectory,length,duration,"
         "states_valid,states_satisfy,segments_valid,segments_satisfy,word_satisfies,tree_motions,"
         "product_states,automaton_states,time_limit,without_last_motion_rejected\n";
  out << std::setprecision(17);
  for (const TaskResult& r : results) {
    const Task& k = *r.task;
    const auto prefix = [&](std::size_t seed, std::string_view planner) {
      out << k.world_name << ',' << spec_name(k.spec) << ',' << k.props.size() << ',' << seed << ',' << planner
          << ',';
    };
    for (std::size_t i = 0; i < r.tlmp.size(); ++i) {
      const TlmpRun& x = r.tlmp[i];
      prefix(i + 1, "tlmp");
      out << (x.planned && x.accepted ? 1 : 0) << ',' << x.seconds_plan + x.seconds_trajectory << ','
          << x.seconds_plan << ',' << x.seconds_trajectory << ',' << x.length << ',' << x.duration << ','
          << x.samples_valid << ',' << x.samples_satisfy << ",,," << x.word_satisfies << ",,"
          << x.product_states << ',' << x.buchi_states << ",,\n";
    }
    for (std::size_t i = 0; i < r.ompl.size(); ++i) {
      const OmplRun& x = r.ompl[i];
      prefix(i + 1, "ompl");
      out << x.solved << ',' << x.seconds << ",,," << x.length << ',' << x.duration << ',' << x.check.states_valid
          << ',' << x.check.states_satisfy << ',' << x.check.segments_valid << ',' << x.check.segments_satisfy
          << ",," << x.tree_motions << ',' << x.product_states << ',' << x.automaton_states << ','
          << o.time_limit << ',' << x.without_last_motion_rejected << '\n';
    }
  }
  if (!out) throw std::runtime_error(file + ": cannot write");
}

void print_tables(const std::vector<TaskResult>& results, const Options& o) {
  // Debian's ompl/config.h defines OMPL_VERSION as "": the version is spelled from its parts.
  std::cout << "# OMPL's LTLPlanner and tlmp side by side\n\n"
            << "OMPL " << OMPL_MAJOR_VERSION << '.' << OMPL_MINOR_VERSION << '.' << OMPL_PATCH_VERSION
            << " `ompl::control::LTLPlanner` (its Coverage/SequenceAutomaton, "
            << "propagation step " << o.step << " s, 1–" << o.max_steps << " steps per control, |u| ≤ " << kUMax
            << ", time limit " << o.time_limit << " s) against tlmp (cost model "
            << (o.cost == pl::CostModel::Hops ? "hops" : "length")
            << ", event-driven closed loop), on tlmp's triangulation; " << o.seeds
            << " seeds. Times are wall clock: OMPL from set-up to its first satisfying trajectory, tlmp "
               "translate + product + plan (plan) and the closed loop (trajectory). Medians / maxima over "
               "the runs; an OMPL run that fails counts with the time it took; lengths over successful "
               "runs.\n\n";
  std::cout << "| world | task | tlmp plan ms | tlmp trajectory ms | tlmp length | OMPL success | OMPL ms "
               "| OMPL length | OMPL / tlmp time | OMPL / tlmp length |\n"
               "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const TaskResult& r : results) {
    const Task& k = *r.task;
    std::vector<double> plan, traj, total, ompl_time, ompl_length;
    for (const TlmpRun& x : r.tlmp) {
      plan.push_back(x.seconds_plan);
      traj.push_back(x.seconds_trajectory);
      total.push_back(x.seconds_plan + x.seconds_trajectory);
    }
    std::size_t solved = 0;
    for (const OmplRun& x : r.ompl) {
      ompl_time.push_back(x.seconds);
      if (x.solved) {
        ++solved;
        ompl_length.push_back(x.length);
      }
    }
    const TlmpRun& first = r.tlmp.front();
    const std::string task = std::string(spec_name(k.spec)) + " n=" + std::to_string(k.props.size());
    std::cout << "| " << k.world_name << " | " << task << " | ";
    if (!first.planned) {
      std::cout << ms(median(plan)) << " / " << ms(maximum(plan)) << " | no plan | — | OMPL not run | — | — | — | — |\n";
      continue;
    }
    // The median run of OMPL is a failure when fewer than half succeeded.
    const bool median_fails = 2 * solved < r.ompl.size();
    std::cout << ms(median(plan)) << " / " << ms(maximum(plan)) << " | " << ms(median(traj)) << " / "
              << ms(maximum(traj)) << " | " << fixed(first.length, 2) << " | " << count_of(solved, r.ompl.size())
              << " | " << (median_fails ? "> " : "") << ms(median(ompl_time)) << " / " << ms(maximum(ompl_time))
              << " | " << fixed(median(ompl_length), 2) << " / " << fixed(maximum(ompl_length), 2) << " | "
              << (median_fails ? "> " : "") << ratio(median(ompl_time) / median(total)) << "× | "
              << ratio(median(ompl_length) / first.length) << " |\n";
  }

  std::cout << "\nSizes and the independent check (every path walked through tlmp's triangulation; "
               "its label word judged by `logic::evaluate` against the tlmp formula):\n\n"
               "| world | task | triangles | tlmp Büchi / product states | OMPL automaton / product states "
               "| OMPL tree motions (median) | tlmp accepted, word and samples ⊨ φ | OMPL solutions returned: states ⊨ φ "
               "| segments in free space, ⊨ φ | without the last motion ⊭ φ |\n"
               "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const TaskResult& r : results) {
    const Task& k = *r.task;
    const TlmpRun& first = r.tlmp.front();
    std::size_t solved = 0, states_ok = 0, segments_valid = 0, segments_ok = 0, tlmp_ok = 0, minimal = 0;
    std::vector<double> motions;
    std::size_t automaton = 0, product = 0;
    for (const OmplRun& x : r.ompl) {
      motions.push_back(static_cast<double>(x.tree_motions));
      automaton = x.automaton_states;
      product = std::max(product, x.product_states);
      if (!x.returned_solution) continue;
      ++solved;
      states_ok += x.check.states_valid && x.check.states_satisfy ? 1 : 0;
      segments_valid += x.check.segments_valid ? 1 : 0;
      segments_ok += x.check.segments_valid && x.check.segments_satisfy ? 1 : 0;
      minimal += x.without_last_motion_rejected ? 1 : 0;
    }
    for (const TlmpRun& x : r.tlmp) tlmp_ok += x.accepted && x.word_satisfies && x.samples_valid && x.samples_satisfy ? 1 : 0;
    std::cout << "| " << k.world_name << " | " << spec_name(k.spec) << " n=" << k.props.size() << " | "
              << k.t->num_triangles() << " | " << first.buchi_states << " / " << first.product_states << " | ";
    if (r.ompl.empty()) {
      std::cout << "— | — | " << count_of(tlmp_ok, r.tlmp.size()) << " | — | — | — |\n";
      continue;
    }
    std::cout << automaton << " / " << product << " | " << fixed(median(motions), 0) << " | "
              << count_of(tlmp_ok, r.tlmp.size()) << " | " << count_of(states_ok, solved) << " | "
              << count_of(segments_valid, solved) << ", " << count_of(segments_ok, solved) << " | "
              << count_of(minimal, solved) << " |\n";
  }
  std::cout << "\nFormulas: ";
  std::vector<std::string> seen;
  for (const TaskResult& r : results) {
    const std::string f = std::string(spec_name(r.task->spec)) + " n=" + std::to_string(r.task->props.size()) +
                          " on " + r.task->world_name + ": `" + lo::to_string(r.task->phi) + "`";
    seen.push_back(f);
  }
  for (std::size_t i = 0; i < seen.size(); ++i) std::cout << (i ? "; " : "") << seen[i];
  std::cout << ".\n";
}

struct World {
  std::string name;
  std::shared_ptr<const pl::Scene> scene;
  const ab::Triangulation* t = nullptr;  ///< &scene->triangulation
  double seconds_triangulate = 0;
};

World load(const std::string& file) {
  auto scene = std::make_shared<const pl::Scene>(pl::load_scene(file));
  if (!scene->world.initial) throw std::runtime_error(file + ": the world has no initial point");
  const ab::Triangulation* t = &scene->triangulation;
  const double seconds = scene->stats.seconds_total;
  return World{std::filesystem::path(file).stem().string(), std::move(scene), t, seconds};
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  // OMPL informs about every product graph it builds and every tree it grows: keep warnings.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    // Opened first, so that an unwritable file is reported before the runs.
    std::ofstream csv;
    if (o.csv) {
      csv.open(*o.csv);
      if (!csv) throw std::runtime_error(*o.csv + ": cannot write");
    }
    std::vector<World> worlds;
    for (const std::string& file : o.worlds) worlds.push_back(load(file));
    // Tasks first, so that a bad --n is reported before anything runs.
    std::vector<std::unique_ptr<Task>> tasks;
    for (const World& world : worlds) {
      const std::size_t regions = world.t->region_names().size();
      const std::size_t n = o.n.value_or(std::min<std::size_t>(4, regions));
      if (n == 0 || n > regions) {
        std::cerr << "ompl_ltl: error: --n " << n << ": world " << world.name << " has " << regions
                  << " regions\n";
        return 2;
      }
      if (!world.t->disjoint_regions()) {
        std::cerr << "ompl_ltl: warning: the regions of " << world.name
                  << " overlap; OMPL's Coverage/SequenceAutomaton assume exclusive propositions\n";
      }
      double low_x = std::numeric_limits<double>::infinity(), low_y = low_x, high_x = -low_x, high_y = -low_x;
      for (const ab::Point& v : world.t->vertices()) {
        low_x = std::min(low_x, v.x());
        low_y = std::min(low_y, v.y());
        high_x = std::max(high_x, v.x());
        high_y = std::max(high_y, v.y());
      }
      ob::RealVectorBounds bounds(2);
      bounds.setLow(0, low_x);
      bounds.setLow(1, low_y);
      bounds.setHigh(0, high_x);
      bounds.setHigh(1, high_y);
      std::vector<std::uint32_t> regions_used;
      std::vector<std::string> names;
      for (std::size_t i = 0; i < n; ++i) {
        regions_used.push_back(static_cast<std::uint32_t>(i));
        names.push_back(world.t->region_names()[i]);
      }
      auto cells = std::make_shared<TriangleDecomposition>(*world.t, bounds);
      auto decomposition = std::make_shared<PropositionalTriangles>(cells, *world.t, regions_used);
      for (const Spec spec : o.specs) {
        auto task = std::make_unique<Task>();
        task->world_name = world.name;
        task->scene = world.scene;
        task->t = world.t;
        task->x0 = *world.scene->world.initial;
        task->spec = spec;
        task->regions = regions_used;
        task->props = names;
        task->phi = formula_for(spec, names);
        task->bounds = bounds;
        task->decomposition = decomposition;
        tasks.push_back(std::move(task));
      }
    }

    std::vector<TaskResult> results;
    for (const auto& task : tasks) {
      const double diameter = std::hypot(task->bounds.high[0] - task->bounds.low[0],
                                         task->bounds.high[1] - task->bounds.low[1]);
      // Side-function tolerance of the segment walk: far below any feature of the worlds.
      const double tolerance = 1e-12 * diameter;
      TaskResult r;
      r.task = task.get();
      for (std::size_t seed = 1; seed <= o.seeds; ++seed) r.tlmp.push_back(run_tlmp(*task, o.cost));
      const TlmpRun& first = r.tlmp.front();
      std::cerr << task->world_name << " " << spec_name(task->spec) << ": tlmp "
                << (first.planned ? std::string("planned, closed loop ") + (first.accepted ? "accepted" : "not accepted") +
                                        " (" + first.stop_reason + "), word " +
                                        (first.word_satisfies ? "satisfies" : "violates") + " φ, samples " +
                                        (first.samples_satisfy ? "satisfy" : "violate") + " φ"
                                  : "no plan: " + first.diagnosis)
                << '\n';
      // OMPL 1.5's ProductGraph::computeLead dereferences the first accepting product state
      // without checking there is one: an unsatisfiable task would crash it, so it is not run.
      if (r.tlmp.front().planned) {
        for (std::size_t seed = 1; seed <= o.seeds; ++seed) {
          r.ompl.push_back(run_ompl(*task, static_cast<unsigned>(seed), o, tolerance));
          const OmplRun& x = r.ompl.back();
          std::cerr << "  OMPL seed " << seed << ": " << (x.solved ? "solved" : x.returned_solution ? "solved after the time limit" : "failed") << " in "
                    << fixed(x.seconds, 3) << " s"
                    << (x.returned_solution ? ", length " + fixed(x.length, 2) +
                                                  (x.check.segments_valid && x.check.segments_satisfy &&
                                                           x.check.states_satisfy
                                                       ? ", verified"
                                                       : ", CHECK FAILED: " + x.check.violation)
                                            : "")
                    << '\n';
        }
      }
      results.push_back(std::move(r));
    }
    print_tables(results, o);
    std::cout << "\nTriangulation (shared by both planners, not in the times):";
    for (const World& w : worlds) {
      std::cout << " " << w.name << " " << w.t->num_triangles() << " triangles in " << ms(w.seconds_triangulate)
                << " ms;";
    }
    std::cout << "\n";
    if (o.csv) write_csv(csv, *o.csv, results, o);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ompl_ltl: error: " << e.what() << '\n';
    return 2;
  }
}
