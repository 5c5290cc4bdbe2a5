// The open-loop controller (Algorithms 1–2) and the closed-loop supervisor (Algorithm 3 with
// Remark 1) under the adversary of Definition 1, on the paper's Example 1 world and on a small
// hand-made world. Oracles independent of the code under test: the plan's triangle sequence,
// the geometry of the shared edges (computed here from the vertices), the semantics oracle
// logic::evaluate on the observed words, region membership by coordinates, and the input
// bound |u| ≤ u_max on the sampled positions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/hybrid/supervisor.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/semantics.hpp"
#include "tlmp/planning/plan.hpp"

namespace {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace hy = tlmp::hybrid;
namespace lo = tlmp::logic;
namespace pl = tlmp::planning;

const char* const kExample1 = TLMP_BENCHMARKS_DIR "/../worlds/example1.json";
const char* const kCoverage = "F area1 & F area2 & F area3 & F area4";

/// A 8 × 4 room with a square pillar; region a at the bottom left, b at the top right.
const char* const kRoom = R"({
  "name": "room",
  "boundary": [[0,0],[8,0],[8,4],[0,4]],
  "holes": [[[3,1],[5,1],[5,3],[3,3]]],
  "regions": [{"name": "a", "polygon": [[0.5,0.5],[1.5,0.5],[1.5,1.5],[0.5,1.5]]},
              {"name": "b", "polygon": [[6.5,2.5],[7.5,2.5],[7.5,3.5],[6.5,3.5]]}],
  "initial": [1.0, 3.0],
  "mesh": {"max_area": 1.0, "min_angle": 20}
})";

/// A world, its triangulation, one formula's automaton and the planner from the initial point.
struct Task {
  ab::Workspace w;
  ab::Triangulation t;
  lo::Formula phi;
  au::Buchi b;
  ab::Point x0;
  pl::Planner planner;

  Task(ab::Workspace world, const std::string& formula, pl::CostModel cost = pl::CostModel::Hops)
      : w(std::move(world)),
        t(ab::triangulate(w, w.mesh)),
        phi(lo::parse_formula_or_throw(formula)),
        b(au::translate(phi, pl::translate_options_for(t, phi))),
        x0(*w.initial),
        planner(t, b, x0, plan_options(cost)) {}

  static pl::PlanOptions plan_options(pl::CostModel cost) {
    pl::PlanOptions o;
    o.cost = cost;
    return o;
  }
};

Task example1(const std::string& formula = kCoverage) { return Task(ab::load_world(kExample1), formula); }
Task room(const std::string& formula) { return Task(ab::parse_world(kRoom, "room"), formula); }

/// The triangles a plan visits, in order: prefix, then `laps` rounds of a cycle (or nothing more
/// for a halting plan, whose cycle is its goal again).
std::vector<ab::TriangleId> planned_triangles(const pl::Plan& plan, std::size_t laps = 1) {
  std::vector<ab::TriangleId> q;
  for (const auto& s : plan.prefix) q.push_back(s.triangle);
  if (plan.halts) return q;
  for (std::size_t lap = 0; lap < laps; ++lap) {
    for (const auto& s : plan.cycle) q.push_back(s.triangle);
  }
  q.push_back(plan.cycle.front().triangle);
  return q;
}

/// The two vertices q and r share, from the vertex indices (nothing if they share no edge).
std::optional<std::array<ab::Point, 2>> common_edge(const ab::Triangulation& t, ab::TriangleId q,
                                                    ab::TriangleId r) {
  std::vector<ab::Point> common;
  for (auto a : t.triangle(q).vertex) {
    for (auto b : t.triangle(r).vertex) {
      if (a == b) common.push_back(t.vertices()[a]);
    }
  }
  if (common.size() != 2) return std::nullopt;
  return std::array<ab::Point, 2>{common[0], common[1]};
}

double distance_to_segment(const ab::Point& x, const std::array<ab::Point, 2>& s) {
  const ab::Point d = s[1] - s[0];
  const double u = std::clamp((x - s[0]).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (x - (s[0] + u * d)).norm();
}

/// The sample at exactly time t (crossings are sampled at their instant).
std::optional<ab::Point> sample_at(const hy::Trajectory& trajectory, double t) {
  for (const auto& s : trajectory.samples) {
    if (s.t == t) return s.x;
  }
  return std::nullopt;
}

/// Every crossing (not teleport) goes from a triangle to a neighbour, through a point of the
/// edge they share.
void check_crossings_on_shared_edges(const ab::Triangulation& t, const hy::ExecutionResult& r) {
  for (const auto& c : r.trajectory.transitions) {
    if (c.teleport) continue;
    const auto edge = common_edge(t, c.from, c.to);
    INFO("crossing " << c.from << " -> " << c.to << " at t = " << c.t);
    REQUIRE(edge);
    const auto x = sample_at(r.trajectory, c.t);
    REQUIRE(x);
    CHECK(distance_to_segment(*x, *edge) < 1e-7);
  }
}

/// The observed word rebuilt from the trajectory's transitions: the start triangle's label, then
/// the label of each triangle entered (the oracle for ExecutionResult::observed_word's prefix).
std::vector<lo::Letter> letters_entered(const ab::Triangulation& t, const hy::ExecutionResult& r,
                                        ab::TriangleId start) {
  auto letter = [&](ab::TriangleId q) {
    const auto names = t.label_names(q);
    return lo::Letter(names.begin(), names.end());
  };
  std::vector<lo::Letter> word{letter(start)};
  for (const auto& c : r.trajectory.transitions) word.push_back(letter(c.to));
  return word;
}

ab::TriangleId start_triangle(const Task& task) { return *task.t.locate(task.x0).triangle; }

/// Samples are in time order and the robot never moves faster than u_max between two of them
/// (teleports excepted: two samples at one instant).
void check_samples(const hy::Trajectory& trajectory, double u_max) {
  for (std::size_t i = 1; i < trajectory.samples.size(); ++i) {
    const auto& a = trajectory.samples[i - 1];
    const auto& b = trajectory.samples[i];
    REQUIRE(b.t >= a.t);
    if (b.t > a.t) {
      INFO("samples " << i - 1 << " and " << i << " at t = " << a.t << ", " << b.t);
      CHECK((b.x - a.x).norm() <= u_max * (b.t - a.t) * (1 + 1e-6) + 1e-9);
    }
  }
}

}  // namespace

TEST_CASE("open loop on Example 1: every step leaves through the planned edge and φ holds") {
  const Task task = example1();
  const pl::Plan& plan = task.planner.plan();
  REQUIRE(plan.satisfiable);
  REQUIRE(plan.halts);
  const hy::ExecutionResult r = hy::run_open_loop(task.t, task.b, task.planner, task.x0);
  INFO(r.stop_reason);
  CHECK(r.accepted);
  CHECK_FALSE(r.violated);
  CHECK(r.divergences == 0);
  CHECK(r.trajectory.replans.empty());

  // The triangles entered are exactly the plan's, in order.
  std::vector<ab::TriangleId> visited{start_triangle(task)};
  for (const auto& c : r.trajectory.transitions) {
    CHECK_FALSE(c.teleport);
    visited.push_back(c.to);
  }
  CHECK(visited == planned_triangles(plan));
  CHECK(r.crossings == r.trajectory.transitions.size());
  check_crossings_on_shared_edges(task.t, r);
  check_samples(r.trajectory, 1.0);

  // It halts at the centroid of the goal triangle.
  const ab::Point& goal = task.t.triangle(plan.prefix.back().triangle).centroid;
  CHECK((r.trajectory.samples.back().x - goal).norm() < 1e-4);

  // The observed word: the labels entered, the last forever; it satisfies φ.
  std::vector<lo::Letter> word = letters_entered(task.t, r, start_triangle(task));
  const lo::Letter last = word.back();
  word.pop_back();
  CHECK(r.observed_word.prefix == word);
  CHECK(r.observed_word.cycle == std::vector<lo::Letter>{last});
  CHECK(lo::evaluate(task.phi, r.observed_word));
}

TEST_CASE("open loop on a hand-made room follows the plan edge by edge") {
  for (const char* formula : {"F a & F b", "F b & (!b U a)", "G !a & F b"}) {
    INFO(formula);
    const Task task = room(formula);
    const pl::Plan& plan = task.planner.plan();
    REQUIRE(plan.satisfiable);
    const hy::ExecutionResult r = hy::run_open_loop(task.t, task.b, task.planner, task.x0);
    INFO(r.stop_reason);
    CHECK(r.accepted);
    std::vector<ab::TriangleId> visited{start_triangle(task)};
    for (const auto& c : r.trajectory.transitions) visited.push_back(c.to);
    CHECK(visited == planned_triangles(plan));
    check_crossings_on_shared_edges(task.t, r);
    CHECK(lo::evaluate(task.phi, r.observed_word));
  }
}

TEST_CASE("open loop in the length cost model follows its plan too") {
  const Task task(ab::parse_world(kRoom, "room"), "F a & F b", pl::CostModel::Length);
  const hy::ExecutionResult r = hy::run_open_loop(task.t, task.b, task.planner, task.x0);
  INFO(r.stop_reason);
  CHECK(r.accepted);
  std::vector<ab::TriangleId> visited{start_triangle(task)};
  for (const auto& c : r.trajectory.transitions) visited.push_back(c.to);
  CHECK(visited == planned_triangles(task.planner.plan()));
  CHECK(lo::evaluate(task.phi, r.observed_word));
}

TEST_CASE("event-driven supervision without adversary never replans") {
  for (const char* formula : {kCoverage, "G !area4 & F area3", "F (area2 & F area1)"}) {
    INFO(formula);
    const Task task = example1(formula);
    const hy::ExecutionResult open = hy::run_open_loop(task.t, task.b, task.planner, task.x0);
    const hy::ExecutionResult closed = hy::run_closed_loop(task.t, task.b, task.planner, task.x0);
    INFO(closed.stop_reason);
    CHECK(closed.accepted);
    CHECK(closed.trajectory.replans.empty());
    CHECK(closed.divergences == 0);
    CHECK(closed.missed_transitions == 0);
    CHECK(closed.trajectory.teleports.empty());
    // The supervisor only watched: the same crossings as the open loop.
    REQUIRE(closed.trajectory.transitions.size() == open.trajectory.transitions.size());
    for (std::size_t i = 0; i < open.trajectory.transitions.size(); ++i) {
      CHECK(closed.trajectory.transitions[i].to == open.trajectory.transitions[i].to);
    }
    CHECK(lo::evaluate(task.phi, closed.observed_word));
  }
}

TEST_CASE("random teleports: every run ends accepted and its word satisfies φ") {
  const Task task = example1();
  std::set<std::size_t> replan_counts;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    hy::AdversaryOptions adversary;
    adversary.teleports = 3;
    adversary.seed = seed;
    const hy::ExecutionResult r = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, {}, adversary);
    INFO("seed " << seed << ": " << r.stop_reason);
    REQUIRE(r.accepted);
    CHECK_FALSE(r.violated);
    CHECK(r.trajectory.teleports.size() + r.notes.size() == 3);
    for (const auto& jump : r.trajectory.teleports) {
      CHECK(ab::free_space_contains(task.w, jump.to));  // Definition 1 (ii)
      CHECK(jump.t >= 0);
    }
    // Every replan follows a teleport, at its instant (event-driven: nothing else diverges).
    for (const auto& replan : r.trajectory.replans) {
      CHECK(replan.reason == "teleport");
      CHECK(std::any_of(r.trajectory.teleports.begin(), r.trajectory.teleports.end(),
                        [&](const hy::Teleport& j) { return j.t == replan.t; }));
    }
    CHECK(r.observed_word.prefix.size() + 1 == letters_entered(task.t, r, start_triangle(task)).size());
    CHECK(lo::evaluate(task.phi, r.observed_word));
    check_crossings_on_shared_edges(task.t, r);
    replan_counts.insert(r.trajectory.replans.size());
  }
  CHECK(!replan_counts.empty());
}

TEST_CASE("the adversary never teleports into a region the formula forbids") {
  const Task task = example1("G !area1 & F area2 & F area3");
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    hy::AdversaryOptions adversary;
    adversary.teleports = 4;
    adversary.seed = seed;
    const hy::ExecutionResult r = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, {}, adversary);
    INFO("seed " << seed << ": " << r.stop_reason);
    REQUIRE(r.accepted);
    for (const auto& jump : r.trajectory.teleports) CHECK_FALSE(ab::region_contains(task.w, 0, jump.to));
    CHECK(lo::evaluate(task.phi, r.observed_word));
  }
}

TEST_CASE("the adversary is reproducible by its seed") {
  const Task task = room("F a & F b");
  hy::AdversaryOptions adversary;
  adversary.teleports = 2;
  adversary.seed = 7;
  const auto first = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, {}, adversary);
  const auto second = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, {}, adversary);
  REQUIRE(first.trajectory.samples.size() == second.trajectory.samples.size());
  for (std::size_t i = 0; i < first.trajectory.samples.size(); ++i) {
    CHECK(first.trajectory.samples[i].t == second.trajectory.samples[i].t);
    CHECK(first.trajectory.samples[i].x == second.trajectory.samples[i].x);
  }
  adversary.seed = 8;
  const auto other = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, {}, adversary);
  REQUIRE(other.trajectory.teleports.size() == 2);
  CHECK(other.trajectory.teleports[0].to != first.trajectory.teleports[0].to);
}

TEST_CASE("sampled supervision on Example 1 misses transitions and still completes") {
  const Task task = example1();
  for (double dt : {1.0, 2.0}) {
    INFO("sample_dt " << dt);
    hy::ExecutionOptions options;
    options.mode = hy::SupervisionMode::Sampled;
    options.sample_dt = dt;
    const hy::ExecutionResult r = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, options);
    INFO(r.stop_reason);
    CHECK(r.accepted);
    CHECK(r.missed_transitions > 0);
    CHECK(r.divergences > 0);
    CHECK(r.trajectory.replans.size() == r.divergences);
    CHECK(r.crossings >= r.missed_transitions);
    // Replans happen only at sample instants.
    for (const auto& replan : r.trajectory.replans) {
      const double k = replan.t / dt;
      CHECK(std::abs(k - std::round(k)) < 1e-9);
    }
    check_samples(r.trajectory, options.controllers.u_max);
    CHECK(lo::evaluate(task.phi, r.observed_word));
  }
}

TEST_CASE("slow_down completes Example 1 at sampling intervals where plain sampling loops") {
  // Plain sampled supervision at 2.5-4 s misses a 1 × 1 area on every pass (docs/hybrid.md,
  // "Limitation") and stops at max_replans; slowing down after repeated replans from one
  // Büchi state lets a sample see the robot inside it.
  for (const pl::CostModel cost : {pl::CostModel::Hops, pl::CostModel::Length}) {
    const Task task(ab::load_world(kExample1), kCoverage, cost);
    for (double dt : {2.5, 3.0, 4.0}) {
      INFO((cost == pl::CostModel::Hops ? "hops" : "length") << ", sample_dt " << dt);
      hy::ExecutionOptions options;
      options.mode = hy::SupervisionMode::Sampled;
      options.sample_dt = dt;
      options.max_replans = 100;
      const hy::ExecutionResult plain = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, options);
      CHECK_FALSE(plain.accepted);
      CHECK(plain.stop_reason.find("max_replans") != std::string::npos);
      CHECK(plain.min_speed_factor == 1);

      options.slow_down = true;
      const hy::ExecutionResult r = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, options);
      INFO(r.stop_reason);
      CHECK(r.accepted);
      CHECK(r.missed_transitions > 0);
      CHECK(r.min_speed_factor < 1);
      CHECK(r.min_speed_factor >= 1.0 / 64);
      CHECK(r.trajectory.replans.size() == r.divergences);
      for (const auto& replan : r.trajectory.replans) {
        const double k = replan.t / dt;
        CHECK(std::abs(k - std::round(k)) < 1e-9);
      }
      check_samples(r.trajectory, options.controllers.u_max);
      CHECK(lo::evaluate(task.phi, r.observed_word));
    }
  }
}

TEST_CASE("sampled supervision with a short interval sees everything") {
  const Task task = room("F a & F b");
  hy::ExecutionOptions options;
  options.mode = hy::SupervisionMode::Sampled;
  options.sample_dt = 0.01;
  const hy::ExecutionResult r = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, options);
  INFO(r.stop_reason);
  CHECK(r.accepted);
  CHECK(lo::evaluate(task.phi, r.observed_word));
  check_samples(r.trajectory, options.controllers.u_max);
}

TEST_CASE("safe sampling follows the plan's word at every period, one transition per sample") {
  const Task task = example1("G F area1 & G F area3");
  for (double dt : {0.3, 1.0, 3.0, 8.0}) {
    INFO("dt " << dt);
    hy::ExecutionOptions options;
    options.mode = hy::SupervisionMode::Sampled;
    options.sampling = hy::Sampling::Safe;
    options.sample_dt = dt;
    options.laps = 2;
    const hy::ExecutionResult r = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, options);
    INFO(r.stop_reason);
    CHECK(r.accepted);
    CHECK(r.missed_transitions == 0);
    CHECK(r.divergences == 0);
    CHECK(r.trajectory.replans.empty());
    CHECK(lo::evaluate(task.phi, r.observed_word));
    // Every crossing goes to a neighbour, and no two fall into one sampling period.
    const auto& transitions = r.trajectory.transitions;
    for (std::size_t k = 1; k < transitions.size(); ++k) {
      CHECK(transitions[k].from == transitions[k - 1].to);
      CHECK(std::floor(transitions[k].t / dt) > std::floor(transitions[k - 1].t / dt));
    }
  }
}

TEST_CASE("without a progress check a circling plain run goes on; with it, it stops") {
  const Task task = example1("F area1 & F area2 & F area3 & F area4");
  hy::ExecutionOptions options;
  options.mode = hy::SupervisionMode::Sampled;
  options.sample_dt = 3;
  options.max_replans = 300;
  const hy::ExecutionResult unchecked = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, options);
  CHECK_FALSE(unchecked.accepted);
  CHECK_FALSE(unchecked.no_progress);
  CHECK(unchecked.trajectory.replans.size() == 300);
  options.progress_repeats = 20;
  const hy::ExecutionResult checked = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, options);
  INFO(checked.stop_reason);
  CHECK_FALSE(checked.accepted);
  CHECK(checked.no_progress);
  CHECK(checked.trajectory.replans.size() < 300);
  CHECK_THAT(checked.stop_reason, Catch::StartsWith("no progress:"));
}

TEST_CASE("recurrence plans run the requested number of laps") {
  const Task task = example1("G F area1 & G F area2");
  const pl::Plan& plan = task.planner.plan();
  REQUIRE(plan.satisfiable);
  REQUIRE_FALSE(plan.halts);
  for (std::size_t laps : {1, 3}) {
    INFO(laps << " laps");
    hy::ExecutionOptions options;
    options.laps = laps;
    const hy::ExecutionResult open = hy::run_open_loop(task.t, task.b, task.planner, task.x0, options);
    const hy::ExecutionResult closed = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, options);
    for (const hy::ExecutionResult* r : {&open, &closed}) {
      INFO(r->stop_reason);
      CHECK(r->accepted);
      CHECK(r->laps_completed == laps);
      std::vector<ab::TriangleId> visited{start_triangle(task)};
      for (const auto& c : r->trajectory.transitions) visited.push_back(c.to);
      CHECK(visited == planned_triangles(plan, laps));
      CHECK(lo::evaluate(task.phi, r->observed_word));
      // Each lap enters area1 and area2.
      std::size_t in_area1 = 0, in_area2 = 0;
      for (const auto& letter : letters_entered(task.t, *r, start_triangle(task))) {
        in_area1 += letter.count("area1");
        in_area2 += letter.count("area2");
      }
      CHECK(in_area1 >= laps);
      CHECK(in_area2 >= laps);
      // cycle_from marks where the last lap began: the transitions from there on visit exactly
      // one plan cycle, ending where it started (cycle[0]).
      REQUIRE(r->trajectory.cycle_from);
      std::vector<ab::TriangleId> last_lap;
      for (const auto& c : r->trajectory.transitions) {
        if (c.t > *r->trajectory.cycle_from) last_lap.push_back(c.to);
      }
      REQUIRE(last_lap.size() == plan.cycle.size());
      CHECK(last_lap.back() == plan.cycle.front().triangle);
      for (std::size_t i = 0; i + 1 < plan.cycle.size(); ++i) {
        CHECK(last_lap[i] == plan.cycle[i + 1].triangle);
      }
    }
  }
}

TEST_CASE("halting runs have no periodic part") {
  const Task task = example1("F area1 & F area2");
  const hy::ExecutionResult r = hy::run_closed_loop(task.t, task.b, task.planner, task.x0);
  REQUIRE(r.accepted);
  CHECK_FALSE(r.trajectory.cycle_from);
}

TEST_CASE("a scripted teleport into a forbidden region is a violation (Remark 1)") {
  const Task task = example1("G !area1 & F area2");
  hy::AdversaryOptions adversary;
  adversary.script = {{2.0, ab::Point(0.9, 0.9)}};  // inside area1
  REQUIRE(ab::region_contains(task.w, 0, adversary.script[0].to));
  const hy::ExecutionResult r = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, {}, adversary);
  INFO(r.stop_reason);
  CHECK(r.violated);
  CHECK_FALSE(r.accepted);
  REQUIRE(r.trajectory.teleports.size() == 1);
  CHECK(r.trajectory.teleports[0].t == 2.0);
  CHECK(r.trajectory.replans.empty());
  // The run stopped at the teleport, in area1.
  CHECK(r.trajectory.samples.back().t == 2.0);
  CHECK(ab::region_contains(task.w, 0, r.trajectory.samples.back().x));
  CHECK_FALSE(lo::evaluate(task.phi, r.observed_word));
}

TEST_CASE("a scripted teleport that keeps φ satisfiable is replanned from, without redoing") {
  const Task task = example1("F area1 & F area2");
  // Teleport into area2 early: what is left is area1 only.
  hy::AdversaryOptions adversary;
  adversary.script = {{1.0, ab::Point(9.1, 0.8)}};
  REQUIRE(ab::region_contains(task.w, 1, adversary.script[0].to));
  const hy::ExecutionResult r = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, {}, adversary);
  INFO(r.stop_reason);
  CHECK(r.accepted);
  REQUIRE(r.trajectory.replans.size() == 1);
  CHECK(r.trajectory.replans[0].reason == "teleport");
  // Once the robot has left area2 after the jump it never enters it again (area2 is done), and
  // it reaches area1.
  bool after = false, left_area2 = false, area1 = false, area2_again = false;
  for (const auto& c : r.trajectory.transitions) {
    if (c.teleport) {
      after = true;
      continue;
    }
    if (!after) continue;
    const auto names = task.t.label_names(c.to);
    const bool in_area2 = std::count(names.begin(), names.end(), "area2") > 0;
    area1 = area1 || std::count(names.begin(), names.end(), "area1") > 0;
    area2_again = area2_again || (left_area2 && in_area2);
    left_area2 = left_area2 || !in_area2;
  }
  CHECK(area1);
  CHECK_FALSE(area2_again);
  CHECK(lo::evaluate(task.phi, r.observed_word));
}

TEST_CASE("an unsatisfiable specification ends the run at once, not accepted") {
  const Task task = example1("F area1 & G !area1");
  REQUIRE_FALSE(task.planner.plan().satisfiable);
  const hy::ExecutionResult r = hy::run_closed_loop(task.t, task.b, task.planner, task.x0);
  CHECK_FALSE(r.accepted);
  CHECK(r.stop_reason.find("no plan") != std::string::npos);
  CHECK(r.trajectory.transitions.empty());
}

TEST_CASE("max_time and max_replans bound the run") {
  const Task task = example1();
  hy::ExecutionOptions options;
  options.max_time = 5;
  const auto short_run = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, options);
  CHECK_FALSE(short_run.accepted);
  CHECK(short_run.trajectory.samples.back().t <= 5.0 + 1e-9);
  CHECK(short_run.stop_reason.find("max_time") != std::string::npos);

  hy::ExecutionOptions no_replans;
  no_replans.max_replans = 0;
  hy::AdversaryOptions adversary;
  adversary.script = {{1.0, ab::Point(5.0, 1.0)}};
  const auto stopped = hy::run_closed_loop(task.t, task.b, task.planner, task.x0, no_replans, adversary);
  CHECK_FALSE(stopped.accepted);
  CHECK(stopped.stop_reason.find("max_replans") != std::string::npos);
}

TEST_CASE("bad options and bad adversary scripts are rejected with a message") {
  const Task task = example1();
  const auto message_of = [&](const hy::ExecutionOptions& o, const hy::AdversaryOptions& a,
                              ab::Point x0) -> std::string {
    try {
      hy::run_closed_loop(task.t, task.b, task.planner, x0, o, a);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no exception)";
  };
  hy::ExecutionOptions sampled;
  sampled.mode = hy::SupervisionMode::Sampled;
  for (double dt : {0.0, -1.0, std::nan("")}) {
    sampled.sample_dt = dt;
    CHECK_THAT(message_of(sampled, {}, task.x0), Catch::Contains("sample_dt"));
  }
  hy::ExecutionOptions event_driven_slow_down;
  event_driven_slow_down.slow_down = true;
  CHECK_THAT(message_of(event_driven_slow_down, {}, task.x0), Catch::Contains("slow_down"));
  hy::ExecutionOptions zero_laps;
  zero_laps.laps = 0;
  CHECK_THAT(message_of(zero_laps, {}, task.x0), Catch::Contains("laps"));

  hy::AdversaryOptions in_hole;
  in_hole.script = {{1.0, ab::Point(2.7, 2.5)}};  // inside the first hole
  REQUIRE_FALSE(ab::free_space_contains(task.w, in_hole.script[0].to));
  CHECK_THAT(message_of({}, in_hole, task.x0), Catch::Contains("script[0]") && Catch::Contains("outside the free space"));
  hy::AdversaryOptions negative_time;
  negative_time.script = {{-1.0, ab::Point(5.0, 1.0)}};
  CHECK_THAT(message_of({}, negative_time, task.x0), Catch::Contains("script[0]"));
  hy::AdversaryOptions bad_horizon;
  bad_horizon.teleports = 1;
  bad_horizon.horizon = -3;
  CHECK_THAT(message_of({}, bad_horizon, task.x0), Catch::Contains("horizon"));

  CHECK_THAT(message_of({}, {}, ab::Point(2.7, 2.5)), Catch::Contains("free space"));
  // A start point elsewhere than the planner's.
  CHECK_THAT(message_of({}, {}, ab::Point(9.0, 7.0)), Catch::Contains("plan"));
}
