// The systems D' the product is built over (planning_system, triangle_of) checked against the
// geometry, and the length cost model: a plan's cost is the length of the polyline through its
// points, it equals the optimum of an independently built crossing product (Dijkstra), and it
// is never above the length of the hops plan's path.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "planning/support.hpp"
#include "tlmp/abstraction/fts.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/planning/plan.hpp"

using namespace planning_test;

namespace {

GridSpec rooms() {
  GridSpec g;
  g.width = 3;
  g.height = 2;
  g.labels.resize(12);
  g.labels[0] = g.labels[1] = {"a"};
  g.labels[9] = {"c"};
  g.labels[10] = g.labels[11] = {"b"};
  return g;
}

au::Buchi translate_for(const ab::Triangulation& t, const std::string& formula) {
  const lg::Formula phi = lg::parse_formula_or_throw(formula);
  return au::translate(phi, pl::translate_options_for(t, phi));
}

/// The path of a plan through its points (Plan's layout): the prefix, then the cycle closed.
std::vector<ab::Point> path_of(const pl::Plan& plan) {
  std::vector<ab::Point> points;
  for (const auto& s : plan.prefix) points.push_back(s.point);
  if (plan.halts) {
    points.push_back(plan.cycle[0].point);
    return points;
  }
  for (const auto& s : plan.cycle) points.push_back(s.point);
  points.push_back(plan.cycle[0].point);
  return points;
}

/// The cost in the length model of the lasso a hops plan describes: its triangles lifted to
/// the crossing system. If the prefix enters the cycle by another edge than the cycle's own
/// closing edge, the first lap belongs to the prefix.
double lifted_length(const ab::Triangulation& t, const pl::Plan& hops, const ab::Point& x0, double beta) {
  auto mid = [&](ab::TriangleId a, ab::TriangleId b) {
    for (auto [r, k] : neighbours(t, a.index())) {
      if (r == b.index()) return midpoint(t, a.index(), k);
    }
    FAIL("not neighbours");
    return ab::Point(0, 0);
  };
  std::vector<ab::Point> prefix = {x0};
  for (std::size_t i = 1; i < hops.prefix.size(); ++i) prefix.push_back(mid(hops.prefix[i - 1].triangle, hops.prefix[i].triangle));
  if (hops.halts) {
    const ab::Point last = prefix.back();
    return polyline(prefix) + beta * (last - centroid(t, hops.cycle[0].triangle.index())).norm();
  }
  const auto& c = hops.cycle;
  const std::size_t m = c.size();
  std::vector<ab::Point> lap;
  for (std::size_t i = 0; i < m; ++i) lap.push_back(mid(c[(i + m - 1) % m].triangle, c[i].triangle));
  lap.push_back(lap.front());
  double cost = beta * polyline(lap);
  const bool same_entry = !hops.prefix.empty() && hops.prefix.back().triangle == c[m - 1].triangle;
  if (same_entry) {
    prefix.push_back(lap.front());
    return cost + polyline(prefix);
  }
  // The prefix (or x0 itself) enters c[0] elsewhere: go once round to the closing entry.
  if (!hops.prefix.empty()) prefix.push_back(mid(hops.prefix.back().triangle, c[0].triangle));
  for (std::size_t i = 1; i < m; ++i) prefix.push_back(mid(c[i - 1].triangle, c[i].triangle));
  prefix.push_back(lap.front());
  return cost + polyline(prefix);
}

}  // namespace

TEST_CASE("the hops system is the FTS started in T(x0)") {
  const ab::Triangulation t = grid_world(rooms());
  const au::Buchi b = translate_for(t, "F a & F b");
  const au::LetteredSystem d = pl::planning_system(t, b, centroid(t, 4), pl::CostModel::Hops);
  REQUIRE(d.graph.num_vertices() == t.num_triangles());
  CHECK(d.initial == std::vector<std::uint32_t>{4});
  CHECK(d.edge_cost.empty());
  for (std::size_t q = 0; q < t.num_triangles(); ++q) {
    std::set<std::uint32_t> expected;
    for (auto [r, k] : neighbours(t, q)) expected.insert(static_cast<std::uint32_t>(r));
    const auto succ = d.graph.successors(static_cast<std::uint32_t>(q));
    CHECK(std::set<std::uint32_t>(succ.begin(), succ.end()) == expected);
    CHECK(d.letters[d.letter[q]] == valuation(b, label_of(t, ab::TriangleId(static_cast<std::uint32_t>(q)))));
    CHECK(pl::triangle_of(t, pl::CostModel::Hops, static_cast<std::uint32_t>(q)).index() == q);
  }
}

TEST_CASE("the crossing system's states, edges and costs follow the triangle edges") {
  const ab::Triangulation t = grid_world(rooms());
  const au::Buchi b = translate_for(t, "F a & F b");
  const std::size_t n = t.num_triangles();
  for (std::size_t q0 : {std::size_t{0}, std::size_t{7}, n - 1}) {
    const ab::Point x0 = 0.5 * centroid(t, q0) + 0.5 * t.vertices()[t.triangles()[q0].vertex[1]];
    const au::LetteredSystem d = pl::planning_system(t, b, x0, pl::CostModel::Length);
    const auto start = static_cast<std::uint32_t>(3 * n + q0);
    REQUIRE(d.graph.num_vertices() == start + 1);
    CHECK(d.initial == std::vector<std::uint32_t>{start});
    REQUIRE(d.edge_cost.size() == d.graph.num_edges());
    REQUIRE(d.halt_cost.size() == d.graph.num_vertices());
    for (std::uint32_t state = 0; state <= start; ++state) {
      const bool placeholder = state >= 3 * n && state < start;
      const std::size_t q = state >= 3 * n ? state - 3 * n : state / 3;
      CHECK(pl::triangle_of(t, pl::CostModel::Length, state).index() == q);
      CHECK(d.letters[d.letter[state]] == valuation(b, label_of(t, ab::TriangleId(static_cast<std::uint32_t>(q)))));
      if (placeholder) {
        CHECK(d.graph.successors(state).empty());
        continue;
      }
      const ab::Point entry = state == start ? x0 : midpoint(t, q, static_cast<int>(state % 3));
      CHECK(d.halt_cost[state] == Approx((entry - centroid(t, q)).norm()));
      // One edge per neighbour q' across edge k of q, to (q', the edge of q' facing q).
      std::set<std::pair<std::uint32_t, double>> expected, got;
      for (auto [r, k] : neighbours(t, q)) {
        int back = -1;
        for (auto [r2, k2] : neighbours(t, r)) {
          if (r2 == q) back = k2;
        }
        const double cost = (entry - midpoint(t, q, k)).norm();
        expected.insert({static_cast<std::uint32_t>(3 * r + back), std::round(cost * 1e9)});
      }
      for (std::uint32_t e = d.graph.first_edge(state); e < d.graph.end_edge(state); ++e) {
        got.insert({d.graph.targets[e], std::round(d.edge_cost[e] * 1e9)});
      }
      CHECK(got == expected);
    }
  }
  CHECK_THROWS_WITH(pl::planning_system(t, b, ab::Point(5, 5), pl::CostModel::Length),
                    Catch::Contains("(5, 5)") && Catch::Contains("free space"));
}

TEST_CASE("length plans: exact polyline cost, optimal, never longer than the hops path") {
  const std::vector<GridSpec> worlds = {rooms(), [] {
                                          GridSpec g = rooms();
                                          g.width = 4;
                                          g.labels.resize(16);
                                          g.labels[14] = g.labels[15] = {"a"};
                                          return g;
                                        }()};
  int checked = 0;
  for (const GridSpec& spec : worlds) {
    const ab::Triangulation t = grid_world(spec);
    for (const char* formula : {"F a & F b", "G F a & G F b", "F(b & F a)", "G !c & F b", "F G b",
                                "G F a & G F b & G !c", "(!b U a) & F b", "F a & G !a"}) {
      for (std::size_t q0 : {std::size_t{3}, std::size_t{6}}) {
        for (double beta : {1.0, 0.25, 4.0}) {
          INFO(formula << " from triangle " << q0 << ", beta " << beta);
          const au::Buchi b = translate_for(t, formula);
          const ab::Point x0 = 0.7 * centroid(t, q0) + 0.3 * t.vertices()[t.triangles()[q0].vertex[2]];
          pl::PlanOptions options;
          options.cost = pl::CostModel::Length;
          options.beta = beta;
          const pl::Planner planner(t, b, x0, options);
          const pl::Plan& plan = planner.plan();
          const ExplicitProduct a = explicit_product(length_system(t, q0, x0), b);
          const double oracle = optimal_cost(a, a.first, beta);
          REQUIRE(plan.satisfiable == (oracle < kInf));
          if (!plan.satisfiable) continue;
          ++checked;
          CHECK(plan.cost == Approx(oracle).epsilon(1e-7));
          CHECK(!invalid_run(t, b, plan, ab::TriangleId(static_cast<std::uint32_t>(q0))));
          CHECK(lg::evaluate(lg::parse_formula_or_throw(formula), plan_word(t, plan)));
          REQUIRE(!plan.prefix.empty());
          CHECK(plan.prefix.front().point == x0);
          // Points are crossing midpoints: each lies on the edge shared with the step before.
          for (std::size_t i = 1; i < plan.prefix.size(); ++i) {
            const auto& prev = plan.prefix[i - 1];
            const auto& here = plan.prefix[i];
            bool on_shared_edge = false;
            for (auto [r, k] : neighbours(t, prev.triangle.index())) {
              if (r == here.triangle.index()) on_shared_edge = here.point.isApprox(midpoint(t, prev.triangle.index(), k));
            }
            CHECK(on_shared_edge);
          }
          // The cost is the polyline's length: prefix to the cycle, β × the closed cycle.
          std::vector<ab::Point> prefix;
          for (const auto& s : plan.prefix) prefix.push_back(s.point);
          std::vector<ab::Point> cycle;
          if (plan.halts) {
            cycle = {plan.prefix.back().point, plan.cycle[0].point};
            CHECK(plan.cycle[0].point.isApprox(centroid(t, plan.cycle[0].triangle.index())));
          } else {
            prefix.push_back(plan.cycle[0].point);
            for (const auto& s : plan.cycle) cycle.push_back(s.point);
            cycle.push_back(plan.cycle[0].point);
          }
          CHECK(plan.prefix_cost == Approx(polyline(prefix)));
          CHECK(plan.cycle_cost == Approx(polyline(cycle)));
          CHECK(plan.cost == Approx(polyline(prefix) + beta * polyline(cycle)));
          if (beta == 1.0) CHECK(plan.cost == Approx(polyline(path_of(plan))));
          // The hops plan is a lasso of the crossing system too: never cheaper.
          pl::PlanOptions hops_options;
          hops_options.beta = beta;
          const pl::Planner hops(t, b, x0, hops_options);
          REQUIRE(hops.plan().satisfiable);
          CHECK(plan.cost <= lifted_length(t, hops.plan(), x0, beta) + 1e-9);
        }
      }
    }
  }
  CHECK(checked > 40);
}

TEST_CASE("a U-turn costs nothing, yet plans take no needless detours") {
  // Two triangles, a in the second: G F a & G F !a goes back and forth across the diagonal,
  // which is free in the midpoint model; among the equally short plans the one with fewest
  // crossings (the hops plan's count) is returned.
  const ab::Triangulation t = grid_world([] {
    GridSpec g;
    g.width = 1;
    g.labels = {{}, {"a"}};
    return g;
  }());
  const au::Buchi b = translate_for(t, "G F a & G F !a");
  pl::PlanOptions options;
  options.cost = pl::CostModel::Length;
  const pl::Planner planner(t, b, centroid(t, 0), options);
  const pl::Plan& plan = planner.plan();
  const pl::Planner hops(t, b, centroid(t, 0));
  REQUIRE(plan.satisfiable);
  REQUIRE(!plan.halts);
  CHECK(plan.cycle_cost == Approx(0).margin(1e-12));
  CHECK(plan.prefix_cost == Approx((centroid(t, 0) - midpoint(t, 0, 1)).norm()));
  CHECK(static_cast<double>(plan.prefix.size() + plan.cycle.size()) == hops.plan().cost);
}

TEST_CASE("replanning in the length model starts at the given point") {
  const ab::Triangulation t = grid_world(rooms());
  const au::Buchi b = translate_for(t, "G F a & G F b");
  pl::PlanOptions options;
  options.cost = pl::CostModel::Length;
  const pl::Planner planner(t, b, centroid(t, 3), options);
  int satisfiable = 0;
  for (std::size_t q : {std::size_t{0}, std::size_t{5}, std::size_t{8}}) {
    for (std::size_t s = 0; s < b.num_states(); ++s) {
      const ab::Point x = 0.5 * centroid(t, q) + 0.5 * t.vertices()[t.triangles()[q].vertex[0]];
      INFO("triangle " << q << ", state " << s);
      const au::StateId ts(static_cast<std::uint32_t>(s));
      const pl::Plan plan = planner.replan(x, ts);
      const ExplicitProduct a = explicit_product(length_system(t, q, x), b);
      const double oracle = optimal_cost(a, {a.id(4 * q + 3, s)}, 1.0);
      REQUIRE(plan.satisfiable == (oracle < kInf));
      if (!plan.satisfiable) continue;
      ++satisfiable;
      CHECK(plan.cost == Approx(oracle).epsilon(1e-7));
      CHECK(!invalid_run(t, b, plan, ab::TriangleId(static_cast<std::uint32_t>(q)), ts));
      CHECK(plan.prefix.front().point == x);
    }
  }
  CHECK(satisfiable > 0);
}
