#pragma once
// Algorithm 3 line 15 and Remark 1: after a divergence, the continuation from (T(x), s) for the
// cheapest tracked Büchi state s that can still accept from T(x) — or none, a violation.

#include <optional>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/hybrid/controller.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::hybrid::detail {

/// The chosen Büchi state to replan from, with its plan when choosing it needed one.
struct Continuation {
  automata::StateId buchi;
  std::optional<planning::Plan> plan;
};

/// The cost-to-go of (q, s) on the planner's policy, if (q, s) is one of its product states
/// (in the length model, the cheapest entry into q).
std::optional<double> policy_cost(const abstraction::Triangulation& t, const planning::Planner& planner,
                                  TriangleId q, automata::StateId s);

/// A point of the free space that locates in q: x itself, or x moved a little towards q's
/// centroid when x is on an edge that locates in the neighbour.
Point point_in(const abstraction::Triangulation& t, TriangleId q, const Point& x);

/// Remark 1: nothing when no state of `tracked` can accept from q (a violation); otherwise the
/// tracked state of least cost-to-go from q (the policy's cost, or a fresh plan from x when
/// (q, s) was not reached from x0), the first one on ties.
std::optional<Continuation> cheapest_continuation(const abstraction::Triangulation& t,
                                                  const planning::Planner& planner,
                                                  const std::vector<automata::StateId>& tracked,
                                                  TriangleId q, const Point& x);

/// The continuation's plan from x (computed now unless choosing it already did); throws
/// std::logic_error when it does not start in q.
planning::Plan continuation_plan(const planning::Planner& planner, Continuation continuation,
                                 TriangleId q, const Point& x);

}  // namespace tlmp::hybrid::detail
