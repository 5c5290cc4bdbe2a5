// Verification campaigns: one case = a random world, a random satisfiable
// formula over its regions and a random adversary, planned, executed in closed loop and checked
// by the module's independent checkers. Random numbers are drawn from std::mt19937_64 by hand
// (not through the implementation-defined standard distributions), so a seed gives the same
// case on every platform.
#include "tlmp/verify/campaign.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/hybrid/supervisor.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/semantics.hpp"
#include "tlmp/planning/plan.hpp"
#include "tlmp/planning/task.hpp"
#include "tlmp/verify/certificate.hpp"
#include "tlmp/verify/continuous.hpp"
#include "tlmp/verify/trajectory.hpp"

namespace tlmp::verify {

namespace {

/// The progress check of the closed loop (hybrid::ExecutionOptions::progress_repeats), as in
/// tlmp simulate: a circling run stops instead of going on to max_replans.
constexpr std::size_t kProgressRepeats = 50;

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace hy = tlmp::hybrid;
namespace lo = tlmp::logic;
namespace pl = tlmp::planning;

using Clock = std::chrono::steady_clock;

// ---- portable random numbers ----

double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
  return lo + (hi - lo) * u;
}

std::size_t uniform_index(std::mt19937_64& rng, std::size_t lo, std::size_t hi) {
  return lo + static_cast<std::size_t>(rng() % (hi - lo + 1));
}

bool coin(std::mt19937_64& rng, double p) { return uniform(rng, 0, 1) < p; }

// ---- random worlds ----

/// A convex hole inscribed in a circle, away from the boundary and from the holes already
/// placed (disjoint circles, with a margin), so that the free space stays connected.
struct Disc {
  ab::Point c;
  double r = 0;
};

constexpr double kHoleMargin = 0.35;

std::optional<Disc> place_hole(std::mt19937_64& rng, const RandomWorldOptions& o,
                               const std::vector<Disc>& holes) {
  for (int attempt = 0; attempt < 50; ++attempt) {
    const double r = uniform(rng, 0.4, 1.0);
    const Disc d{{uniform(rng, r + kHoleMargin, o.width - r - kHoleMargin),
                  uniform(rng, r + kHoleMargin, o.height - r - kHoleMargin)},
                 r};
    const bool clear = std::all_of(holes.begin(), holes.end(), [&](const Disc& h) {
      return (h.c - d.c).norm() > h.r + d.r + kHoleMargin;
    });
    if (clear) return d;
  }
  return std::nullopt;
}

ab::Polygon convex_polygon_in(std::mt19937_64& rng, const Disc& d) {
  const std::size_t k = uniform_index(rng, 3, 6);
  std::vector<double> angle(k);
  for (double& a : angle) a = uniform(rng, 0, 2 * std::numbers::pi);
  std::sort(angle.begin(), angle.end());
  ab::Polygon p;
  for (double a : angle) p.push_back(d.c + d.r * ab::Point(std::cos(a), std::sin(a)));
  return p;
}

ab::Polygon rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

struct Box {
  double x0, y0, x1, y1;
};

/// A region box next to `other` (sharing part of one side, so the two closed regions touch)
/// or overlapping it by a fraction.
Box box_near(std::mt19937_64& rng, const Box& other, bool overlap) {
  const double w = uniform(rng, 0.6, 1.6), h = uniform(rng, 0.6, 1.6);
  const double shift_x = overlap ? (other.x1 - other.x0) * 0.5 : 0;
  const double shift_y = overlap ? (other.y1 - other.y0) * 0.5 : 0;
  switch (uniform_index(rng, 0, 3)) {
    case 0:  // right
      return {other.x1 - shift_x, other.y0, other.x1 - shift_x + w, other.y0 + h};
    case 1:  // left
      return {other.x0 - w + shift_x, other.y0, other.x0 + shift_x, other.y0 + h};
    case 2:  // above
      return {other.x0, other.y1 - shift_y, other.x0 + w, other.y1 - shift_y + h};
    default:  // below
      return {other.x0, other.y0 - h + shift_y, other.x0 + w, other.y0 + shift_y};
  }
}

Box clamp_to(const Box& b, const RandomWorldOptions& o) {
  return {std::max(b.x0, 0.0), std::max(b.y0, 0.0), std::min(b.x1, o.width),
          std::min(b.y1, o.height)};
}

bool usable(const Box& b) { return b.x1 - b.x0 > 0.3 && b.y1 - b.y0 > 0.3; }

std::vector<Box> random_region_boxes(std::mt19937_64& rng, const RandomWorldOptions& o) {
  const std::size_t k = uniform_index(rng, o.min_regions, std::max(o.min_regions, o.max_regions));
  std::vector<Box> boxes;
  for (int attempt = 0; boxes.size() < k && attempt < 100; ++attempt) {
    Box b;
    if (!boxes.empty() && coin(rng, o.touching)) {
      const Box& other = boxes[uniform_index(rng, 0, boxes.size() - 1)];
      b = clamp_to(box_near(rng, other, coin(rng, 0.3)), o);
    } else {
      const double w = uniform(rng, 0.6, 1.8), h = uniform(rng, 0.6, 1.8);
      const double x = uniform(rng, 0, o.width - w), y = uniform(rng, 0, o.height - h);
      b = {x, y, x + w, y + h};
    }
    if (usable(b)) boxes.push_back(b);
  }
  return boxes;
}

/// The initial point: in the free space, outside every region — or, with probability
/// `start_in_region`, inside one, so that formulas like `a U !a` start where they are decided
/// by the leaving instant (the closed-set reading).
std::optional<ab::Point> initial_point(std::mt19937_64& rng, const ab::Workspace& w,
                                       const RandomWorldOptions& o) {
  const bool want_region = coin(rng, o.start_in_region);
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const ab::Point x(uniform(rng, 0.05, o.width - 0.05), uniform(rng, 0.05, o.height - 0.05));
    if (!ab::free_space_contains(w, x)) continue;
    bool in_region = false;
    for (std::size_t r = 0; r < w.regions.size() && !in_region; ++r) {
      in_region = ab::region_contains(w, r, x);
    }
    if (in_region == want_region) return x;
  }
  return std::nullopt;
}

/// Positions along [0, length] of blocks 1–2.5 long separated (and kept from both ends) by
/// corridors 0.5–1 wide.
std::vector<std::pair<double, double>> block_spans(std::mt19937_64& rng, double length) {
  std::vector<std::pair<double, double>> spans;
  double x = uniform(rng, 0.5, 1.0);
  for (;;) {
    const double block = uniform(rng, 1.0, 2.5);
    if (x + block + 0.5 > length) break;
    spans.emplace_back(x, x + block);
    x += block + uniform(rng, 0.5, 1.0);
  }
  return spans;
}

/// RandomWorldOptions::narrow: a grid of rectangular blocks with corridors between them, a
/// fifth of the blocks left out.
std::vector<ab::Polygon> corridor_blocks(std::mt19937_64& rng, const RandomWorldOptions& o) {
  std::vector<ab::Polygon> blocks;
  const auto columns = block_spans(rng, o.width);
  const auto rows = block_spans(rng, o.height);
  for (const auto& [x0, x1] : columns) {
    for (const auto& [y0, y1] : rows) {
      if (!coin(rng, 0.2)) blocks.push_back(rectangle(x0, y0, x1, y1));
    }
  }
  return blocks;
}

std::optional<ab::Workspace> try_random_world(std::mt19937_64& rng, const RandomWorldOptions& o) {
  ab::Workspace input;
  input.name = "random";
  input.boundary = rectangle(0, 0, o.width, o.height);
  if (o.narrow > 0 && coin(rng, o.narrow)) {
    input.name = "narrow";
    input.holes = corridor_blocks(rng, o);
  } else {
    std::vector<Disc> discs;
    const std::size_t holes = uniform_index(rng, 0, o.max_holes);
    for (std::size_t i = 0; i < holes; ++i) {
      if (auto d = place_hole(rng, o, discs)) {
        discs.push_back(*d);
        input.holes.push_back(convex_polygon_in(rng, *d));
      }
    }
  }
  const std::vector<Box> boxes = random_region_boxes(rng, o);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    ab::Region region;
    region.name = "r" + std::to_string(i + 1);
    region.polygon = rectangle(boxes[i].x0, boxes[i].y0, boxes[i].x1, boxes[i].y1);
    input.regions.push_back(std::move(region));
  }
  input.mesh.max_area = o.max_area;
  ab::Workspace w;
  try {
    w = ab::make_workspace(std::move(input), "random world");
  } catch (const ab::WorldError&) {
    return std::nullopt;  // e.g. a region wholly inside a hole: draw again
  }
  const auto x0 = initial_point(rng, w, o);
  if (!x0) return std::nullopt;
  w.initial = *x0;
  return w;
}

// ---- formulas ----

/// Patterns of the motion-planning literature (coverage, sequencing, recurrence, avoidance,
/// reactive response), instantiated with random regions; half the draws, the other half
/// randltl's random formulas, which are often trivial or unsatisfiable in the world.
lo::Formula pattern_formula(std::mt19937_64& rng, const std::vector<std::string>& names) {
  const auto pick = [&] { return lo::Formula::ap(names[uniform_index(rng, 0, names.size() - 1)]); };
  const lo::Formula a = pick(), b = pick(), c = pick();
  using F = lo::Formula;
  switch (uniform_index(rng, 0, 9)) {
    case 0: return F::And({F::F(a), F::F(b)});
    case 1: return F::F(F::And({a, F::F(b)}));
    case 2: return F::And({F::G(F::F(a)), F::G(F::F(b))});
    case 3: return F::And({F::G(F::F(a)), F::G(F::Not(c))});
    case 4: return F::U(F::Not(b), a);
    case 5: return F::And({F::F(a), F::G(F::Not(c))});
    case 6: return F::G(F::Implies(a, F::F(b)));
    case 7: return F::And({F::F(F::G(a)), F::G(F::Not(b))});
    case 8: return F::U(a, F::Not(a));
    default: return F::And({F::F(a), F::F(b), F::F(c)});
  }
}

/// Reach-avoid and recurrence-avoid tasks: a safety conjunct G !c the sampled supervisor may
/// miss being violated between two samples.
lo::Formula safety_pattern(std::mt19937_64& rng, const std::vector<std::string>& names) {
  const auto pick = [&] { return lo::Formula::ap(names[uniform_index(rng, 0, names.size() - 1)]); };
  const lo::Formula a = pick(), b = pick(), c = pick();
  using F = lo::Formula;
  switch (uniform_index(rng, 0, 2)) {
    case 0: return F::And({F::F(a), F::G(F::Not(c))});
    case 1: return F::And({F::G(F::F(a)), F::G(F::F(b)), F::G(F::Not(c))});
    default: return F::And({F::F(a), F::F(b), F::G(F::Not(c))});
  }
}

lo::Formula draw_formula(std::mt19937_64& rng, const std::vector<std::string>& names,
                         const CampaignOptions& o, bool prefer_safety) {
  if (prefer_safety && coin(rng, o.sampled_safety)) return safety_pattern(rng, names);
  if (coin(rng, 0.5)) return pattern_formula(rng, names);
  const std::size_t size = uniform_index(rng, o.formula_size_min,
                                         std::max(o.formula_size_min, o.formula_size_max));
  return lo::random_formula(rng, names, size, lo::OperatorWeights::ltl_without_next());
}

/// A formula with a plan from x0 on the world's scene (planning::Task, Algorithm 1), drawn up
/// to `attempts` times; translation or product limits count as a failed draw.
std::optional<pl::Task> satisfiable_task(std::mt19937_64& rng,
                                         const std::shared_ptr<const pl::Scene>& scene,
                                         const CampaignOptions& o, bool prefer_safety,
                                         std::size_t& draws) {
  for (draws = 1; draws <= o.formula_attempts; ++draws) {
    const lo::Formula phi = o.formulas.empty()
                                ? draw_formula(rng, scene->triangulation.region_names(), o, prefer_safety)
                                : o.formulas[uniform_index(rng, 0, o.formulas.size() - 1)];
    if (phi.is_constant()) continue;
    try {
      pl::Task task(scene, phi);
      if (task.plan().satisfiable) return task;
    } catch (const std::exception&) {
      // a limit: draw another formula
    }
  }
  return std::nullopt;
}

// ---- checks ----

/// The controllers the execution used: in event-driven and safe sampled mode every crossing
/// was made by the exit controller of its triangle towards the next, and terminal controllers ran in every
/// triangle where the robot halted or made a U-turn (a superset: the terminal controller of
/// every triangle entered); in sampled mode crossings between samples may be made by a
/// field acting outside its triangle, so the controllers are those of the initial plan.
std::vector<ControllerUse> used_controllers(const ab::Triangulation& t, const pl::Plan& plan,
                                            const hy::ExecutionResult& r, bool event_driven) {
  std::vector<ControllerUse> uses = plan_controllers(t, plan);
  const auto add = [&](ControllerUse u) {
    if (std::find(uses.begin(), uses.end(), u) == uses.end()) uses.push_back(u);
  };
  if (event_driven) {
    for (const hy::Transition& c : r.trajectory.transitions) {
      if (!c.teleport) add({c.from, c.to});
      add({c.to, std::nullopt});
    }
  }
  return uses;
}

CertificateOptions certificate_options(const CampaignOptions& o, std::uint64_t seed) {
  CertificateOptions c;
  c.numerical = o.numerical_certificate;
  c.interior_points = 2;
  c.edge_points = 1;
  c.seed = seed;
  return c;
}

/// Sampled mode: a safety conjunct of φ violated by the actual trajectory (a region entered for
/// a positive duration, the right-continuous reading) that the supervisor did not report.
bool unseen_safety_violation(const ab::Workspace& w, lo::Formula phi, const TimedPath& path,
                             const hy::ExecutionResult& r) {
  if (r.violated) return false;
  VerifyOptions options;
  options.boundaries = BoundaryConvention::Entered;
  options.robustness = false;
  for (lo::Formula safety : safety_conjuncts(phi)) {
    if (!verify_trajectory(w, safety, path, options).formula_holds) return true;
  }
  return false;
}

/// A message on one line (a CSV field; CGAL's messages span several).
std::string one_line(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\n' || c == '\r' ? ' ' : c;
  return out;
}

/// Records why a property failed.
void fail(CaseResult& r, const std::string& why) {
  if (!r.failure.empty()) r.failure += "; ";
  r.failure += one_line(why);
}

/// The properties of a case that ran (the CaseResult comment lists them).
void check_properties(CaseResult& r) {
  if (!r.certified) fail(r, "a controller the execution used is not certified");
  if (!r.discrete_continuous_agree) {
    fail(r, std::string("discrete verdict ") + (r.discrete ? "true" : "false") +
                " but continuous (right-continuous reading) " +
                (r.continuous_entered ? "true" : "false"));
  }
  if (r.mode == CaseMode::SafeSampled) {
    if (!r.accepted) fail(r, "the safe sampled run did not complete the task (" + r.failure_note + ")");
    if (r.missed_transitions != 0) fail(r, "the safe sampled run missed transitions");
    if (!r.discrete) fail(r, "the observed word does not satisfy the formula");
    if (!r.continuous_entered) fail(r, "the trajectory does not satisfy the formula (continuous)");
  }
  if (r.mode == CaseMode::EventDriven) {
    if (!r.accepted) fail(r, "the event-driven run did not complete the task");
    if (!r.discrete) fail(r, "the observed word does not satisfy the formula");
    if (!r.continuous_entered) fail(r, "the trajectory does not satisfy the formula (continuous)");
  }
}

ab::Workspace draw_case_world(std::mt19937_64& rng, const CampaignOptions& o, std::uint64_t seed) {
  if (!o.worlds.empty()) return o.worlds[seed % o.worlds.size()];
  std::optional<ab::Workspace> world;
  for (int attempt = 0; attempt < 20 && !world; ++attempt) world = try_random_world(rng, o.world);
  if (!world) throw std::runtime_error("no valid random world in 20 draws");
  return std::move(*world);
}

void run_checked_case(CaseResult& r, std::mt19937_64& rng, const CampaignOptions& o) {
  const ab::Workspace w = draw_case_world(rng, o, r.seed);
  r.regions = w.regions.size();
  r.holes = w.holes.size();
  std::shared_ptr<const pl::Scene> scene;
  try {
    scene = std::make_shared<const pl::Scene>(pl::make_scene(w, {}, "the case's world"));
  } catch (const pl::TaskError& e) {
    r.untriangulable = true;
    r.failure_note = one_line(e.what());
    return;
  }
  const ab::Triangulation& t = scene->triangulation;
  r.triangles = t.num_triangles();

  // Sampled cases favour tasks with a safety conjunct: what missed transitions can break.
  std::optional<pl::Task> task =
      satisfiable_task(rng, scene, o, r.mode != CaseMode::EventDriven, r.formula_draws);
  if (!task) {
    r.skipped = true;
    return;
  }
  r.formula = lo::to_string(task->formula());

  hy::ExecutionOptions execution;
  const bool event_driven = r.mode == CaseMode::EventDriven;
  execution.mode = event_driven ? hy::SupervisionMode::EventDriven : hy::SupervisionMode::Sampled;
  execution.sampling = r.mode == CaseMode::SafeSampled ? hy::Sampling::Safe : hy::Sampling::Plain;
  execution.sample_dt = r.sample_dt == 0 ? o.sample_dt : r.sample_dt;
  execution.max_time = 1e4;
  execution.max_replans = 500;
  execution.progress_repeats = kProgressRepeats;
  hy::AdversaryOptions adversary;
  adversary.teleports = uniform_index(rng, 0, o.max_teleports);
  if (r.mode == CaseMode::SafeSampled) adversary.teleports = 0;
  adversary.seed = r.seed;
  r.teleports = adversary.teleports;
  const hy::ExecutionResult run =
      hy::run_closed_loop(t, task->automaton(), task->planner(), task->start(), execution, adversary);
  r.accepted = run.accepted;
  r.supervisor_violated = run.violated;
  r.crossings = run.crossings;
  r.replans = run.trajectory.replans.size();
  r.missed_transitions = run.missed_transitions;
  r.no_progress = run.no_progress;
  if (!run.accepted) r.failure_note = one_line(run.stop_reason);

  const std::vector<ControllerUse> uses =
      used_controllers(t, task->planner().plan(), run, r.mode != CaseMode::Sampled);
  const CertificateReport report = check_controllers(t, w, uses, certificate_options(o, r.seed));
  r.controllers = uses.size();
  r.certified = report.ok();

  r.discrete = lo::evaluate(task->formula(), run.observed_word);
  const TimedPath path = timed_path(run.trajectory);
  VerifyOptions closed;
  const Verdict closed_verdict = verify_trajectory(w, task->formula(), path, closed);
  r.continuous_closed = closed_verdict.formula_holds;
  r.robustness = closed_verdict.robustness.value_or(0);
  VerifyOptions entered;
  entered.boundaries = BoundaryConvention::Entered;
  entered.robustness = false;
  r.continuous_entered = verify_trajectory(w, task->formula(), path, entered).formula_holds;
  r.discrete_continuous_agree = r.discrete == r.continuous_entered;
  if (!event_driven) r.unseen_safety_violation = unseen_safety_violation(w, task->formula(), path, run);
  check_properties(r);
}

}  // namespace

ab::Workspace random_world(std::mt19937_64& rng, const RandomWorldOptions& options) {
  if (!(options.width > 2 && options.height > 2)) {
    throw std::invalid_argument("random_world: width and height must exceed 2");
  }
  if (options.min_regions == 0 || options.min_regions > options.max_regions) {
    throw std::invalid_argument("random_world: need 1 <= min_regions <= max_regions");
  }
  for (int attempt = 0; attempt < 100; ++attempt) {
    if (auto w = try_random_world(rng, options)) return std::move(*w);
  }
  throw std::runtime_error("random_world: no valid world in 100 draws");
}

std::vector<lo::Formula> safety_conjuncts(lo::Formula phi) {
  std::vector<lo::Formula> conjuncts;
  if (phi.is(lo::Op::And)) {
    for (lo::Formula f : phi.children()) conjuncts.push_back(f);
  } else {
    conjuncts.push_back(phi);
  }
  std::erase_if(conjuncts, [](lo::Formula f) { return !f.is_syntactic_safety() || f.is_boolean(); });
  return conjuncts;
}

CaseResult run_case(std::uint64_t seed, const CampaignOptions& options) {
  CaseResult r;
  r.seed = seed;
  r.mode = CaseMode::EventDriven;
  if (options.sampled_every != 0) {
    if (seed % options.sampled_every == 0) r.mode = CaseMode::Sampled;
    if (options.safe_sampled && seed % options.sampled_every == 1) r.mode = CaseMode::SafeSampled;
  }
  if (r.mode != CaseMode::EventDriven) {
    const std::vector<double>& dts = options.sample_dts;
    r.sample_dt = dts.empty() ? options.sample_dt
                              : dts[(seed / std::max<std::size_t>(options.sampled_every, 1)) % dts.size()];
  }
  const auto start = Clock::now();
  std::mt19937_64 rng(seed);
  try {
    run_checked_case(r, rng, options);
  } catch (const std::exception& e) {
    fail(r, std::string("internal error: ") + e.what());
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

ab::Workspace case_world(std::uint64_t seed, const CampaignOptions& options) {
  std::mt19937_64 rng(seed);
  return draw_case_world(rng, options, seed);
}

}  // namespace tlmp::verify
