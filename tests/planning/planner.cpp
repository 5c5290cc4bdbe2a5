// The Planner on small grid worlds against independent oracles: the optimal hops cost and
// satisfiability of the explicit product (Def. 5 written out, shortest paths by Dijkstra), the
// brute-force enumeration of the FTS's lassos judged by logic::evaluate, the plan checked as
// a run of B step by step; how plans count steps; the feedback policy from every product
// state; replanning from other points and automaton states.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "planning/support.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/planning/plan.hpp"

using namespace planning_test;

namespace {

/// 4 × 2 cells: a bottom-left, c bottom of the third column, b top-right; start top-left.
GridSpec strip() {
  GridSpec g;
  g.width = 4;
  g.height = 2;
  g.labels.resize(16);
  auto cell = [&](int i, int j, const Names& n) {
    g.labels[2 * (j * 4 + i)] = n;
    g.labels[2 * (j * 4 + i) + 1] = n;
  };
  cell(0, 0, {"a"});
  cell(2, 0, {"c"});
  cell(3, 1, {"b"});
  return g;
}

/// 3 × 2 cells with overlapping regions: one triangle in a and b, a corridor of c.
GridSpec overlapping() {
  GridSpec g;
  g.width = 3;
  g.height = 2;
  g.labels.resize(12);
  g.labels[0] = {"a"};
  g.labels[1] = {"a", "b"};
  g.labels[4] = {"c"};
  g.labels[5] = {"c"};
  g.labels[10] = {"b"};
  g.labels[11] = {"b", "c"};
  return g;
}

/// 3 × 1 cells without the middle one: two components, a on the left, b on the right.
GridSpec split() {
  GridSpec g;
  g.width = 3;
  g.height = 1;
  g.labels = {{"a"}, {}, {}, {}, {}, {"b"}};
  g.removed = {false, false, true, true, false, false};
  return g;
}

au::Buchi translate_for(const ab::Triangulation& t, const std::string& formula) {
  const lg::Formula phi = lg::parse_formula_or_throw(formula);
  return au::translate(phi, pl::translate_options_for(t, phi));
}

const std::vector<std::string> kFormulas = {
    "F a & F b",     "G F a & G F b",   "F(a & F b)",       "G !c & F a",   "a U b",
    "F G a",         "F a & G !a",      "G a",              "F (a & b)",    "G F a & F G !a",
    "!a U b",        "G(a -> F b)",     "F G (a | b)",      "G F c & G !a", "F a & F b & F c",
    "G(b -> !F a)",  "(F a) U b",       "G F b & F G !c",
};

struct Case {
  std::string world;
  ab::Triangulation t;
  std::size_t start;
};

std::vector<Case> cases() {
  std::vector<Case> all;
  all.push_back({"strip", grid_world(strip()), 8});
  all.push_back({"strip from b", grid_world(strip()), 15});
  all.push_back({"overlapping", grid_world(overlapping()), 7});
  all.push_back({"split", grid_world(split()), 1});
  return all;
}

}  // namespace

TEST_CASE("hops plans have the explicit product's optimal cost and satisfy the formula") {
  int satisfiable = 0, unsatisfiable = 0;
  for (const Case& c : cases()) {
    for (const std::string& formula : kFormulas) {
      INFO(c.world << ", from triangle " << c.start << ": " << formula);
      const lg::Formula phi = lg::parse_formula_or_throw(formula);
      const au::Buchi b = translate_for(c.t, formula);
      const ab::Point x0 = centroid(c.t, c.start);
      const pl::Planner planner(c.t, b, x0);
      const pl::Plan& plan = planner.plan();

      const System d = hops_system(c.t, c.start);
      const ExplicitProduct a = explicit_product(d, b);
      const double oracle = optimal_cost(a, a.first, 1.0);
      REQUIRE(plan.satisfiable == (oracle < kInf));

      constexpr int kBound = 7;
      const WalkOracle walks = enumerate_lassos(c.t, c.start, phi, kBound);
      if (walks.satisfiable) CHECK(plan.satisfiable);
      if (!plan.satisfiable) {
        ++unsatisfiable;
        CHECK(plan.diagnosis.has_value());
        CHECK(plan.prefix.empty());
        continue;
      }
      ++satisfiable;
      CHECK(!plan.diagnosis);
      CHECK(plan.cost == oracle);
      CHECK(plan.cost == plan.prefix_cost + plan.cycle_cost);
      const auto problem = invalid_run(c.t, b, plan, ab::TriangleId(static_cast<std::uint32_t>(c.start)));
      INFO((problem ? *problem : std::string("valid run")));
      CHECK(!problem);
      CHECK(lg::evaluate(phi, plan_word(c.t, plan)));
      // The cheapest FTS lasso whose word satisfies φ costs no more than the product's (whose
      // cycle may have to go round an FTS cycle more than once); within the bound it is found.
      if (plan.cost <= kBound) {
        CHECK(walks.satisfiable);
        CHECK(walks.best <= plan.cost);
      }
      // Steps: a cycle plan crosses prefix.size() + cycle.size() edges; a halting plan lists
      // its goal at the end of the prefix and again (at the centroid) as the cycle.
      if (plan.halts) {
        CHECK(plan.prefix_cost == static_cast<double>(plan.prefix.size()) - 1);
        CHECK(plan.cycle_cost == 0);
        CHECK(plan.cycle.size() == 1);
      } else {
        CHECK(plan.prefix_cost == static_cast<double>(plan.prefix.size()));
        CHECK(plan.cycle_cost == static_cast<double>(plan.cycle.size()));
      }
      if (!plan.prefix.empty()) CHECK(plan.prefix.front().point == x0);
      // Statistics are those of the product searched.
      CHECK(plan.stats.triangles == c.t.num_triangles());
      CHECK(plan.stats.buchi_states == b.num_states());
      CHECK(plan.stats.product_states == planner.product().num_states());
      CHECK(plan.stats.product_edges == planner.product().num_edges());
      CHECK(plan.stats.full_product_states == c.t.num_triangles() * b.num_states() + b.initial_states().size());
      CHECK(plan.stats.memory_bytes >= planner.product().memory_bytes());
    }
  }
  CHECK(satisfiable > 30);
  CHECK(unsatisfiable > 10);
}

TEST_CASE("the cycle weight beta trades prefix against cycle cost") {
  const ab::Triangulation t = grid_world(strip());
  for (const char* formula : {"G F a & G F b", "G F c & F G !c | G F a", "F b & G F a"}) {
    for (double beta : {0.0, 0.5, 3.0}) {
      INFO(formula << ", beta " << beta);
      const au::Buchi b = translate_for(t, formula);
      pl::PlanOptions options;
      options.beta = beta;
      const pl::Planner planner(t, b, centroid(t, 8), options);
      const ExplicitProduct a = explicit_product(hops_system(t, 8), b);
      REQUIRE(planner.plan().satisfiable);
      CHECK(planner.plan().cost == Approx(optimal_cost(a, a.first, beta)));
      CHECK(planner.plan().cost == Approx(planner.plan().prefix_cost + beta * planner.plan().cycle_cost));
    }
  }
}

TEST_CASE("a plan from inside a region that holds forever halts at once") {
  const ab::Triangulation t = grid_world(strip());
  const au::Buchi b = translate_for(t, "F G a");
  const pl::Planner planner(t, b, centroid(t, 0));
  const pl::Plan& plan = planner.plan();
  REQUIRE(plan.satisfiable);
  CHECK(plan.halts);
  CHECK(plan.cost == 0);
  REQUIRE(plan.prefix.size() == 1);
  CHECK(plan.prefix[0].triangle == ab::TriangleId(0));
  CHECK(plan.cycle[0].point.isApprox(centroid(t, 0)));
}

TEST_CASE("the policy from every product state reaches acceptance") {
  const ab::Triangulation t = grid_world(strip());
  // PlanOptions::optimal: every value is the optimum; by default the values of recurrences
  // may be costs of other accepting lassos, at least the optimum, and the guarantee holds.
  for (const bool optimal : {true, false})
  for (const char* formula : {"F a & F b", "G F a & G F b", "G !c & F b", "!c U b", "G(a -> F b)", "F G a"}) {
    INFO(formula << (optimal ? " (optimal)" : " (default)"));
    const au::Buchi b = translate_for(t, formula);
    pl::PlanOptions options;
    options.optimal = optimal;
    const pl::Planner planner(t, b, centroid(t, 8), options);
    const au::Product& product = planner.product();
    const ExplicitProduct a = explicit_product(hops_system(t, 8), b);
    int accepting_states = 0;
    for (std::uint32_t p = 0; p < product.num_states(); ++p) {
      if (product.system[p] == au::Product::kStart) continue;
      const ab::TriangleId q(product.system[p]);
      const au::StateId s(product.buchi[p]);
      const double oracle = optimal_cost(a, {a.id(q.index(), s.index())}, 1.0);
      REQUIRE(planner.can_accept(q, s) == (oracle < kInf));
      REQUIRE(planner.next_step(q, s).has_value() == (oracle < kInf));
      if (oracle == kInf) continue;
      ++accepting_states;
      if (optimal) {
        CHECK(planner.policy().cost[p] == oracle);
      } else {
        CHECK(planner.policy().cost[p] >= oracle);
      }
      // Follow the policy until it halts or closes a loop, checking every step against Def. 5.
      std::map<std::pair<std::size_t, std::size_t>, std::size_t> seen;
      std::vector<std::pair<std::size_t, std::size_t>> path = {{q.index(), s.index()}};
      bool halted = false;
      for (std::size_t i = 0; i <= product.num_states(); ++i) {
        const auto [qi, si] = path.back();
        if (seen.count(path.back())) break;
        seen[path.back()] = i;
        const auto step = planner.next_step(ab::TriangleId(static_cast<std::uint32_t>(qi)), au::StateId(static_cast<std::uint32_t>(si)));
        REQUIRE(step);
        if (step->triangle.index() == qi && step->buchi.index() == si) {
          CHECK(a.halting[a.id(qi, si)]);
          CHECK(step->point.isApprox(centroid(t, qi)));
          halted = true;
          break;
        }
        REQUIRE(adjacent(t, ab::TriangleId(static_cast<std::uint32_t>(qi)), step->triangle));
        REQUIRE(has_edge(b, si, step->buchi.index(), valuation(b, label_of(t, step->triangle))));
        path.push_back({step->triangle.index(), step->buchi.index()});
      }
      CHECK((halted || seen.count(path.back())));
      if (!halted) {
        bool accepting = false;
        for (std::size_t i = seen[path.back()]; i + 1 < path.size(); ++i) {
          accepting = accepting || b.is_accepting(au::StateId(static_cast<std::uint32_t>(path[i].second)));
        }
        CHECK(accepting);
      }
    }
    CHECK(accepting_states > 0);
  }
}

TEST_CASE("violation check and next step outside the product") {
  const ab::Triangulation t = grid_world(strip());
  const au::Buchi b = translate_for(t, "G !c & F b");
  const pl::Planner planner(t, b, centroid(t, 8));
  const ExplicitProduct a = explicit_product(hops_system(t, 8), b);
  int outside = 0;
  for (std::size_t q = 0; q < t.num_triangles(); ++q) {
    for (std::size_t s = 0; s < b.num_states(); ++s) {
      const ab::TriangleId tq(static_cast<std::uint32_t>(q));
      const au::StateId ts(static_cast<std::uint32_t>(s));
      if (planner.product().find(tq.value(), ts)) continue;
      ++outside;
      CHECK(!planner.next_step(tq, ts));
      CHECK(planner.can_accept(tq, ts) == (optimal_cost(a, {a.id(q, s)}, 1.0) < kInf));
    }
  }
  CHECK(outside > 0);
  CHECK(!planner.can_accept(ab::TriangleId(1000), au::StateId(0)));
  CHECK(!planner.next_step(ab::TriangleId(0), au::StateId(1000)));
}

TEST_CASE("replanning from another point and automaton state") {
  const ab::Triangulation t = grid_world(strip());
  int replans = 0, fresh = 0;
  for (const bool optimal : {true, false})
  for (const char* formula : {"F a & F b", "G F a & G F b", "F(a & F b)", "G !c & F b"}) {
    INFO(formula << (optimal ? " (optimal)" : " (default)"));
    const au::Buchi b = translate_for(t, formula);
    pl::PlanOptions options;
    options.optimal = optimal;
    const pl::Planner planner(t, b, centroid(t, 8), options);
    const ExplicitProduct a = explicit_product(hops_system(t, 8), b);
    for (std::size_t q = 0; q < t.num_triangles(); ++q) {
      for (std::size_t s = 0; s < b.num_states(); ++s) {
        const ab::TriangleId tq(static_cast<std::uint32_t>(q));
        const au::StateId ts(static_cast<std::uint32_t>(s));
        // A point of q other than its centroid: the plan starts there.
        const ab::Point x = 0.6 * centroid(t, q) + 0.4 * t.vertices()[t.triangles()[q].vertex[0]];
        INFO("from triangle " << q << ", state " << s);
        const pl::Plan plan = planner.replan(x, ts);
        const double oracle = optimal_cost(a, {a.id(q, s)}, 1.0);
        REQUIRE(plan.satisfiable == (oracle < kInf));
        (planner.product().find(tq.value(), ts) ? replans : fresh) += 1;
        if (!plan.satisfiable) {
          CHECK(plan.diagnosis.has_value());
          continue;
        }
        if (optimal) {
          CHECK(plan.cost == oracle);
        } else {
          CHECK(plan.cost >= oracle);
        }
        const auto problem = invalid_run(t, b, plan, tq, ts);
        INFO((problem ? *problem : std::string("valid run")));
        CHECK(!problem);
        const auto& first = plan.prefix.empty() ? plan.cycle.front() : plan.prefix.front();
        CHECK(first.triangle == tq);
        CHECK(first.buchi == ts);
        if (!plan.prefix.empty()) CHECK(first.point == x);
      }
    }
  }
  CHECK(replans > 0);
  CHECK(fresh > 0);
}

TEST_CASE("bad input is rejected with a message naming it") {
  const ab::Triangulation t = grid_world(strip());
  const au::Buchi b = translate_for(t, "F a");
  CHECK_THROWS_WITH(pl::Planner(t, b, ab::Point(7, 0.5)), Catch::Contains("(7, 0.5)") && Catch::Contains("free space"));
  CHECK_THROWS_AS(pl::Planner(t, b, ab::Point(-1, 1)), std::invalid_argument);
  pl::PlanOptions negative;
  negative.beta = -1;
  CHECK_THROWS_WITH(pl::Planner(t, b, centroid(t, 0), negative), Catch::Contains("beta"));
  pl::PlanOptions nan;
  nan.beta = std::nan("");
  CHECK_THROWS_AS(pl::Planner(t, b, centroid(t, 0), nan), std::invalid_argument);
  const pl::Planner planner(t, b, centroid(t, 8));
  CHECK_THROWS_WITH(planner.replan(ab::Point(9, 9), au::StateId(0)), Catch::Contains("(9, 9)"));
  CHECK_THROWS_WITH(planner.replan(centroid(t, 0), au::StateId(99)), Catch::Contains("99"));
  pl::PlanOptions small;
  small.product.max_states = 3;
  CHECK_THROWS_AS(pl::Planner(t, b, centroid(t, 8), small), au::ProductLimit);
}

TEST_CASE("translator options group the regions a formula mentions when they are disjoint") {
  const ab::Triangulation disjoint = grid_world(strip());
  const auto options = pl::translate_options_for(disjoint, lg::parse_formula_or_throw("F a & G !c & F zz"));
  REQUIRE(options.exclusive.size() == 1);
  CHECK(std::set<std::string>(options.exclusive[0].begin(), options.exclusive[0].end()) ==
        std::set<std::string>{"a", "c"});
  CHECK(pl::translate_options_for(disjoint, lg::parse_formula_or_throw("F a & G !zz")).exclusive.empty());
  const ab::Triangulation overlap = grid_world(overlapping());
  CHECK(pl::translate_options_for(overlap, lg::parse_formula_or_throw("F a & F b")).exclusive.empty());
}
