// The controllers a certificate covers (certificate.hpp): every controller of the
// triangulation, or those run_open_loop uses for a plan.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "common.hpp"
#include "tlmp/verify/certificate.hpp"

namespace tlmp::verify {

using namespace detail;

namespace {

namespace ab = tlmp::abstraction;
namespace hy = tlmp::hybrid;

/// A plan step starting closer than this (barycentric units) to its exit edge is a U-turn:
/// run_open_loop's kOnExitEdge, so that plan_controllers lists what run_open_loop uses.
constexpr double kOnExitEdge = 1e-6;

}  // namespace

std::vector<ControllerUse> all_controllers(const ab::Triangulation& t) {
  std::vector<ControllerUse> uses;
  for (std::size_t k = 0; k < t.num_triangles(); ++k) {
    const TriangleId q(static_cast<std::uint32_t>(k));
    const ab::Triangle& triangle = t.triangle(q);
    for (int e = 0; e < 3; ++e) {
      if (triangle.edge_kind[e] == ab::EdgeKind::Interior && triangle.neighbour[e]) {
        uses.push_back({q, triangle.neighbour[e]});
      }
    }
    uses.push_back({q, std::nullopt});
  }
  return uses;
}

std::vector<ControllerUse> plan_controllers(const ab::Triangulation& t, const planning::Plan& plan) {
  std::vector<ControllerUse> uses;
  if (!plan.satisfiable || (plan.prefix.empty() && plan.cycle.empty())) return uses;
  const auto add = [&](ControllerUse use) {
    if (std::find(uses.begin(), uses.end(), use) == uses.end()) uses.push_back(use);
  };
  // The steps as run_open_loop walks them: a halting plan's prefix ends at its goal (the cycle
  // is the goal once more); a recurrence plan runs prefix, cycle, cycle, … — two laps show
  // every (previous, current, next) triple, the second one entering cycle[0] from its end.
  std::vector<planning::PlanStep> steps;
  if (plan.halts) {
    steps = plan.prefix.empty() ? plan.cycle : plan.prefix;
  } else {
    steps = plan.prefix;
    for (int lap = 0; lap < 2; ++lap) steps.insert(steps.end(), plan.cycle.begin(), plan.cycle.end());
    if (!plan.cycle.empty()) steps.push_back(plan.cycle.front());
  }
  for (const planning::PlanStep& s : steps) {
    if (s.triangle.index() >= t.num_triangles()) {
      throw std::invalid_argument("plan_controllers: the plan's triangle " +
                                  std::to_string(s.triangle.value()) + " is out of range (" +
                                  std::to_string(t.num_triangles()) + " triangles)");
    }
  }
  const std::size_t last = plan.halts ? steps.size() : steps.size() - 1;
  for (std::size_t k = 0; k < last; ++k) {
    const TriangleId q = steps[k].triangle;
    if (plan.halts && k + 1 == steps.size()) {
      add({q, std::nullopt});
      break;
    }
    const TriangleId next = steps[k + 1].triangle;
    const std::optional<int> edge = hy::shared_edge(t, q, next);
    if (!edge) {
      throw std::invalid_argument("plan_controllers: plan step from triangle " +
                                  std::to_string(q.value()) + " to " + std::to_string(next.value()) +
                                  ": the triangles are not neighbours");
    }
    // A U-turn (entered by the exit edge) first runs the terminal controller: at the start when
    // the start point lies on the exit edge, later when the previous triangle is the next one.
    const bool u_turn =
        k == 0 ? barycentric(geometry_of(t, q, "plan_controllers"), *edge, steps[0].point) < kOnExitEdge
               : steps[k - 1].triangle == next;
    if (u_turn) add({q, std::nullopt});
    add({q, next});
  }
  return uses;
}

}  // namespace tlmp::verify
