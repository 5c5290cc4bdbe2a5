// Replanning (Algorithm 3 line 15) and the violation check (Remark 1); see replanning.hpp.
#include "replanning.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "common.hpp"
#include "plan_cursor.hpp"

namespace tlmp::hybrid::detail {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace pl = tlmp::planning;

std::optional<double> policy_cost(const ab::Triangulation& t, const pl::Planner& planner, TriangleId q,
                                  au::StateId s) {
  const au::Product& a = planner.product();
  const au::Policy& policy = planner.policy();
  std::vector<std::uint32_t> system_states;
  // The planner's system: |Q| states (hops), or 4|Q| (length: 3q + k entered by edge k,
  // 3|Q| + q at the start point).
  const std::size_t n = t.num_triangles();
  if (planner.system().letter.size() == n) {
    system_states.push_back(q.value());
  } else {
    for (std::uint32_t k = 0; k < 3; ++k) system_states.push_back(3 * q.value() + k);
    system_states.push_back(static_cast<std::uint32_t>(3 * n) + q.value());
  }
  std::optional<double> best;
  for (std::uint32_t state : system_states) {
    if (state >= a.system_states) continue;
    const auto p = a.find(state, s);
    if (!p || !policy.can_accept(*p)) continue;
    if (!best || policy.cost[p->index()] < *best) best = policy.cost[p->index()];
  }
  return best;
}

Point point_in(const ab::Triangulation& t, TriangleId q, const Point& x) {
  if (t.locate(x).triangle == q) return x;
  const Point& c = t.triangle(q).centroid;
  for (double step : {1e-9, 1e-6, 1e-3}) {
    const Point y = x + step * (c - x);
    if (t.locate(y).triangle == q) return y;
  }
  return c;
}

std::optional<Continuation> cheapest_continuation(const ab::Triangulation& t, const pl::Planner& planner,
                                                  const std::vector<au::StateId>& tracked,
                                                  TriangleId q, const Point& x) {
  std::optional<Continuation> best;
  double best_cost = kInfinity;
  for (au::StateId s : tracked) {
    if (!planner.can_accept(q, s)) continue;
    std::optional<pl::Plan> fresh;
    std::optional<double> cost = policy_cost(t, planner, q, s);
    if (!cost) {
      // (T(x), s) was not reached from x0: only a plan of its own tells its cost.
      fresh = planner.replan(x, s);
      if (!fresh->satisfiable) continue;
      cost = fresh->cost;
    }
    if (!best || *cost < best_cost) {
      best_cost = *cost;
      best = Continuation{s, std::move(fresh)};
    }
  }
  return best;
}

pl::Plan continuation_plan(const pl::Planner& planner, Continuation continuation, TriangleId q,
                           const Point& x) {
  pl::Plan plan = continuation.plan ? std::move(*continuation.plan) : planner.replan(x, continuation.buchi);
  if (!plan.satisfiable || first_triangle(plan) != q) {
    throw std::logic_error("replan from triangle " + std::to_string(q.value()) + " and Büchi state " +
                           std::to_string(continuation.buchi.value()) +
                           " did not give a plan starting there");
  }
  return plan;
}

}  // namespace tlmp::hybrid::detail
