// planning::Task, the one entry point for Algorithm 1: the same plan as the pipeline written out
// stage by stage (triangulate, translate with the regions' exclusive group, Planner), the mesh
// overrides, the input errors by kind, the refined diagnosis, the warnings, shared scenes and
// the limits.
#include <catch2/catch.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/planning/task.hpp"

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace pl = tlmp::planning;
using tlmp::logic::parse_formula_or_throw;

namespace {

const std::string kWorlds = TLMP_BENCHMARKS_DIR "/../worlds";
const std::string kExample1 = kWorlds + "/example1.json";
constexpr const char* kCoverage = "F area1 & F area2 & F area3 & F area4";

/// The task's kind of error for `make`, or nothing when it does not throw TaskError.
template <typename Make>
std::optional<pl::TaskError::Kind> error_kind(Make make) {
  try {
    make();
  } catch (const pl::TaskError& e) {
    return e.kind();
  }
  return std::nullopt;
}

bool same_steps(const std::vector<pl::PlanStep>& a, const std::vector<pl::PlanStep>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].triangle != b[i].triangle || a[i].buchi != b[i].buchi || a[i].point != b[i].point) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("a task plans as the stages written out do, for both cost models") {
  const auto phi = parse_formula_or_throw(kCoverage);
  for (const pl::CostModel cost : {pl::CostModel::Hops, pl::CostModel::Length}) {
    pl::TaskOptions options;
    options.plan.cost = cost;
    const pl::Task task = pl::load_task(kExample1, phi, options);

    // The oracle: Algorithm 1 by hand.
    const ab::Workspace w = ab::load_world(kExample1);
    const ab::Triangulation t = ab::triangulate(w, w.mesh);
    const au::Buchi b = au::translate(phi, pl::translate_options_for(t, phi));
    const pl::Planner planner(t, b, *w.initial, options.plan);
    const pl::Plan& expected = planner.plan();

    const pl::Plan& plan = task.plan();
    REQUIRE(plan.satisfiable);
    CHECK(task.triangulation().num_triangles() == t.num_triangles());
    CHECK(task.automaton().num_states() == b.num_states());
    CHECK(task.start() == *w.initial);
    CHECK(plan.cost == expected.cost);
    CHECK(plan.halts == expected.halts);
    CHECK(same_steps(plan.prefix, expected.prefix));
    CHECK(same_steps(plan.cycle, expected.cycle));
    CHECK(plan.stats.product_states == expected.stats.product_states);
    CHECK(task.translate_options().exclusive == pl::translate_options_for(t, phi).exclusive);
    CHECK(task.warnings().empty());
  }
}

TEST_CASE("the mesh overrides replace the world's mesh field, and the scene records them") {
  const pl::Scene coarse = pl::load_scene(kExample1);
  pl::MeshOverrides fine;
  fine.max_area = 0.05;
  const pl::Scene refined = pl::load_scene(kExample1, fine);
  CHECK(refined.mesh.max_area == 0.05);
  CHECK(refined.mesh.min_angle == coarse.mesh.min_angle);
  CHECK(refined.triangulation.num_triangles() > 4 * coarse.triangulation.num_triangles());
  for (const ab::Triangle& triangle : refined.triangulation.triangles()) CHECK(triangle.area <= 0.05 + 1e-12);

  // A task made with the overrides plans on the refined mesh.
  pl::TaskOptions options;
  options.mesh = fine;
  const pl::Task task = pl::load_task(kExample1, parse_formula_or_throw(kCoverage), options);
  CHECK(task.triangulation().num_triangles() == refined.triangulation.num_triangles());
  CHECK(task.plan().stats.triangles == refined.triangulation.num_triangles());
}

TEST_CASE("bad input is a TaskError that says which input is wrong") {
  const auto phi = parse_formula_or_throw(kCoverage);
  CHECK(error_kind([&] { pl::load_scene(kWorlds + "/no-such-world.json"); }) == pl::TaskError::Kind::World);
  CHECK(error_kind([&] { pl::load_task(kExample1, parse_formula_or_throw("F area1 & X area2")); }) ==
        pl::TaskError::Kind::Formula);
  pl::TaskOptions outside;
  outside.start = ab::Point(-5, -5);
  CHECK(error_kind([&] { pl::load_task(kExample1, phi, outside); }) == pl::TaskError::Kind::Start);

  ab::Workspace no_initial = ab::load_world(kExample1);
  no_initial.initial.reset();
  const auto scene = std::make_shared<const pl::Scene>(pl::make_scene(no_initial, {}, "my world"));
  try {
    pl::Task task(scene, phi);
    FAIL("a world without an initial point and no start point planned");
  } catch (const pl::TaskError& e) {
    CHECK(e.kind() == pl::TaskError::Kind::Start);
    CHECK_THAT(e.what(), Catch::Contains("my world") && Catch::Contains("no initial point"));
  }
  // With a start point given it plans.
  pl::TaskOptions given;
  given.start = ab::Point(1, 7);
  CHECK(pl::Task(scene, phi, given).plan().satisfiable);
}

TEST_CASE("the exclusive group's empty automaton is diagnosed with the plain one") {
  // Two disjoint regions at once: B with the regions' group is empty, but the formula is
  // satisfiable, so the world (no triangle in both) is to blame, not the formula.
  const pl::Task task = pl::load_task(kExample1, parse_formula_or_throw("F (area1 & area2)"));
  REQUIRE_FALSE(task.plan().satisfiable);
  REQUIRE(task.plan().diagnosis);
  CHECK(task.plan().diagnosis->kind == pl::Diagnosis::Kind::NoLabelSequence);

  // An unsatisfiable formula stays FormulaUnsatisfiable.
  const pl::Task contradiction = pl::load_task(kExample1, parse_formula_or_throw("F area1 & G !area1"));
  REQUIRE(contradiction.plan().diagnosis);
  CHECK(contradiction.plan().diagnosis->kind == pl::Diagnosis::Kind::FormulaUnsatisfiable);
}

TEST_CASE("without exclusive groups the automaton is larger and the plan the same") {
  const auto phi = parse_formula_or_throw(kCoverage);
  pl::TaskOptions plain;
  plain.exclusive = pl::ExclusiveRegions::None;
  const pl::Task grouped = pl::load_task(kExample1, phi);
  const pl::Task ungrouped = pl::load_task(kExample1, phi, plain);
  CHECK(ungrouped.translate_options().exclusive.empty());
  CHECK_FALSE(grouped.translate_options().exclusive.empty());
  CHECK(ungrouped.automaton().num_edges() >= grouped.automaton().num_edges());
  CHECK(ungrouped.plan().cost == grouped.plan().cost);
}

TEST_CASE("a proposition that names no region is a warning, not an error") {
  const pl::Task task = pl::load_task(kExample1, parse_formula_or_throw("F area1 & G !kitchen"));
  CHECK(task.plan().satisfiable);
  REQUIRE(task.warnings().size() == 1);
  CHECK_THAT(task.warnings().front(), Catch::Contains("kitchen is not a region of") &&
                                          Catch::Contains("example1.json"));
}

TEST_CASE("tasks on one shared scene triangulate once and plan independently") {
  const auto scene = std::make_shared<const pl::Scene>(pl::load_scene(kExample1));
  pl::Task first(scene, parse_formula_or_throw("F area1"));
  const pl::Task second(scene, parse_formula_or_throw("G F area2 & G F area3"));
  CHECK(&first.triangulation() == &second.triangulation());
  CHECK(first.shared_scene() == scene);
  CHECK(first.plan().halts);
  CHECK_FALSE(second.plan().halts);
  // A moved task keeps its views valid.
  pl::Task moved = std::move(first);
  CHECK(moved.plan().satisfiable);
  CHECK(&moved.triangulation() == &scene->triangulation);
}

TEST_CASE("the limits of the options stop the task with the library's exceptions") {
  const auto phi = parse_formula_or_throw(kCoverage);
  pl::TaskOptions tiny_automaton;
  tiny_automaton.max_buchi_states = 3;
  CHECK_THROWS_AS(pl::load_task(kExample1, phi, tiny_automaton), au::TranslationLimit);
  pl::TaskOptions tiny_product;
  tiny_product.plan.product.max_states = 10;
  CHECK_THROWS_AS(pl::load_task(kExample1, phi, tiny_product), au::ProductLimit);
}

TEST_CASE("a given automaton or translator replaces the translator, through the same task") {
  const auto scene = std::make_shared<const pl::Scene>(pl::load_scene(kExample1));
  const auto phi = parse_formula_or_throw(kCoverage);
  const pl::Task own(scene, phi);
  pl::TaskOptions given;
  given.automaton = own.automaton();
  const pl::Task from_automaton(scene, phi, given);
  auto triangles = [](const std::vector<pl::PlanStep>& steps) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (const auto& s : steps) out.emplace_back(s.triangle.value(), s.buchi.value());
    return out;
  };
  CHECK(triangles(from_automaton.plan().prefix) == triangles(own.plan().prefix));
  CHECK(triangles(from_automaton.plan().cycle) == triangles(own.plan().cycle));
  CHECK(from_automaton.plan().cost == own.plan().cost);

  pl::TaskOptions external;
  int calls = 0;
  external.translator = [&](tlmp::logic::Formula f) {
    ++calls;
    return au::translate(f);  // without the exclusive group: another automaton, the same cost
  };
  const pl::Task from_translator(scene, phi, external);
  CHECK(calls == 1);
  CHECK(from_translator.plan().cost == own.plan().cost);

  pl::TaskOptions unknown;
  unknown.automaton = au::translate(parse_formula_or_throw("F nowhere"));
  CHECK(error_kind([&] { pl::Task(scene, phi, unknown); }) == pl::TaskError::Kind::Automaton);
}
