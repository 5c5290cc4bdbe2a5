// Diagnoses of tasks without plan, on worlds whose reason is known by construction: an
// unsatisfiable formula, a proposition behind a wall (another connected component), two
// disjoint regions required at once, a start triangle with the wrong label, and a region that
// can only be reached through a forbidden corridor. Worlds triangulated by CGAL
// (make_workspace + triangulate) and grid worlds built by hand.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "planning/support.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/planning/plan.hpp"

using namespace planning_test;
using Kind = pl::Diagnosis::Kind;

namespace {

ab::Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

ab::Region region(const std::string& name, ab::Polygon polygon) {
  ab::Region r;
  r.name = name;
  r.polygon = std::move(polygon);
  return r;
}

ab::Triangulation triangulated(ab::Workspace input) {
  const ab::Workspace w = ab::make_workspace(std::move(input), "test world");
  ab::MeshOptions mesh;
  mesh.max_area = 1.0;
  return ab::triangulate(w, mesh);
}

/// A wall across the whole height: two rooms, `left` in one and `right` in the other.
ab::Triangulation split_world() {
  ab::Workspace w;
  w.boundary = rect(0, 0, 10, 4);
  w.holes = {rect(4, -1, 6, 5)};
  w.regions = {region("left", rect(1, 1, 2, 2)), region("right", rect(7, 1, 9, 3))};
  return triangulated(w);
}

/// A corridor c across the whole height between the start (left) and a (right).
ab::Triangulation corridor_world() {
  ab::Workspace w;
  w.boundary = rect(0, 0, 12, 4);
  w.regions = {region("a", rect(10, 1, 11, 3)), region("c", rect(5, 0, 7, 4)), region("d", rect(1, 1, 2, 2))};
  return triangulated(w);
}

au::Buchi translate_for(const ab::Triangulation& t, const std::string& formula) {
  const lg::Formula phi = lg::parse_formula_or_throw(formula);
  return au::translate(phi, pl::translate_options_for(t, phi));
}

au::Buchi translate_plain(const std::string& formula) {
  return au::translate(lg::parse_formula_or_throw(formula));
}

pl::Diagnosis no_plan(const ab::Triangulation& t, const au::Buchi& b, ab::Point x0) {
  const pl::Planner planner(t, b, x0);
  REQUIRE_FALSE(planner.plan().satisfiable);
  REQUIRE(planner.plan().diagnosis);
  INFO(planner.plan().diagnosis->message);
  // The free function gives the same answer as the planner.
  CHECK(pl::diagnose(t, b, x0).message == planner.plan().diagnosis->message);
  return *planner.plan().diagnosis;
}

}  // namespace

TEST_CASE("an unsatisfiable formula is diagnosed as such") {
  const ab::Triangulation t = corridor_world();
  for (const char* formula : {"a & !a", "F a & G !a", "G F a & F G !a", "false"}) {
    INFO(formula);
    const pl::Diagnosis d = no_plan(t, translate_for(t, formula), {1, 2});
    CHECK(d.kind == Kind::FormulaUnsatisfiable);
    CHECK_THAT(d.message, Catch::Contains("unsatisfiable") && Catch::Contains("accepts no word"));
    CHECK(d.unreachable_propositions.empty());
  }
}

TEST_CASE("a proposition in another connected component") {
  const ab::Triangulation t = split_world();
  for (const char* formula : {"F left & F right", "F right", "G F right & G F left"}) {
    INFO(formula);
    const pl::Diagnosis d = no_plan(t, translate_for(t, formula), {0.5, 0.5});
    CHECK(d.kind == Kind::UnreachablePropositions);
    CHECK(d.unreachable_propositions == std::vector<std::string>{"right"});
    CHECK_THAT(d.message, Catch::Contains("right") && Catch::Contains("another connected component") &&
                              Catch::Contains("(0.5, 0.5)"));
  }
  // From the other room the roles swap; a formula that does not need `right` is satisfiable.
  const pl::Diagnosis d = no_plan(t, translate_for(t, "F left & F right"), {9.5, 3.5});
  CHECK(d.unreachable_propositions == std::vector<std::string>{"left"});
  CHECK(pl::Planner(t, translate_for(t, "F left | F right"), {0.5, 0.5}).plan().satisfiable);
  // A name that is no region at all.
  const pl::Diagnosis unknown = no_plan(t, translate_for(t, "F left & F nowhere"), {0.5, 0.5});
  CHECK(unknown.kind == Kind::UnreachablePropositions);
  CHECK(unknown.unreachable_propositions == std::vector<std::string>{"nowhere"});
  CHECK_THAT(unknown.message, Catch::Contains("nowhere") && Catch::Contains("not a region"));
}

TEST_CASE("two disjoint regions required at once: no label sequence") {
  const ab::Triangulation t = corridor_world();
  // With the regions exclusive, as the translator is told for disjoint regions, φ's automaton
  // is empty; the plain automaton is not, and the diagnosis then names the world's label sets.
  const pl::Diagnosis exclusive = no_plan(t, translate_for(t, "F (a & c)"), {1, 2});
  CHECK(exclusive.kind == Kind::FormulaUnsatisfiable);
  const pl::Diagnosis d = no_plan(t, translate_plain("F (a & c)"), {1, 2});
  CHECK(d.kind == Kind::NoLabelSequence);
  CHECK_THAT(d.message, Catch::Contains("{a}") && Catch::Contains("{c}") && Catch::Contains("{}") &&
                            Catch::Contains("disjoint"));
  CHECK(d.unreachable_propositions.empty());
  // Overlapping regions whose intersection lies in another component (grid world).
  GridSpec g;
  g.width = 3;
  g.labels = {{"a"}, {"b"}, {}, {}, {"a", "b"}, {"a", "b"}};
  g.removed = {false, false, true, true, false, false};
  const ab::Triangulation grid = grid_world(g);
  const pl::Diagnosis apart = no_plan(grid, translate_for(grid, "F (a & b)"), centroid(grid, 0));
  CHECK(apart.kind == Kind::NoLabelSequence);
  CHECK(pl::Planner(grid, translate_for(grid, "F (a & b)"), centroid(grid, 2)).plan().satisfiable);
}

TEST_CASE("the start triangle's label rules the formula out") {
  const ab::Triangulation t = corridor_world();
  const pl::Diagnosis d = no_plan(t, translate_for(t, "d U a"), {1, 3});
  CHECK(d.kind == Kind::NoLabelSequence);
  CHECK_THAT(d.message, Catch::Contains("start triangle"));
  CHECK(pl::Planner(t, translate_for(t, "d U a"), {1.5, 1.5}).plan().satisfiable == false);
}

TEST_CASE("a region reachable only through a forbidden corridor: adjacency") {
  const ab::Triangulation t = corridor_world();
  for (const char* formula : {"F a & G !c", "!c U a"}) {
    INFO(formula);
    const pl::Diagnosis d = no_plan(t, translate_for(t, formula), {1, 3});
    CHECK(d.kind == Kind::Adjacency);
    CHECK_THAT(d.message, Catch::Contains("adjacency") && Catch::Contains("never reach a triangle labelled a") &&
                              Catch::Contains("{c}"));
  }
  CHECK(pl::Planner(t, translate_for(t, "F a"), {1, 3}).plan().satisfiable);
  CHECK(pl::Planner(t, translate_for(t, "F a & G !d"), {1, 3}).plan().satisfiable);
}

TEST_CASE("a replan that cannot succeed says so from the automaton's state") {
  GridSpec g;
  g.width = 3;
  g.labels = {{"a"}, {}, {}, {}, {}, {"b"}};
  g.removed = {false, false, true, true, false, false};
  const ab::Triangulation t = grid_world(g);
  const au::Buchi b = translate_for(t, "F a");
  const pl::Planner planner(t, b, centroid(t, 1));
  REQUIRE(planner.plan().satisfiable);
  int diagnosed = 0;
  for (std::size_t s = 0; s < b.num_states(); ++s) {
    const pl::Plan plan = planner.replan(centroid(t, 3), au::StateId(static_cast<std::uint32_t>(s)));
    if (plan.satisfiable) continue;
    ++diagnosed;
    REQUIRE(plan.diagnosis);
    CHECK(plan.diagnosis->kind == Kind::UnreachablePropositions);
    CHECK(plan.diagnosis->unreachable_propositions == std::vector<std::string>{"a"});
    CHECK_THAT(plan.diagnosis->message, Catch::Contains("with the automaton in state " + std::to_string(s)));
  }
  CHECK(diagnosed > 0);
}
