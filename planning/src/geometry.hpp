#pragma once
// Private to the planning module: the crossing points of the plans (edge midpoints, the start
// point, centroids), point location with the user-facing error, and the diagnosis entry point
// shared by the Planner and the free function.

#include <optional>
#include <string>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::planning::detail {

/// `(x, y)` with enough digits to find the point again.
std::string point_text(const abstraction::Point& x);

/// T(x), or std::invalid_argument naming the point when it is outside the free space.
abstraction::TriangleId locate_or_throw(const abstraction::Triangulation& t,
                                        const abstraction::Point& x);

/// The midpoint of edge k of q (edge k is opposite vertex k).
abstraction::Point edge_midpoint(const abstraction::Triangulation& t, abstraction::TriangleId q,
                                 int k);

/// The index of q's edge shared with `to`; std::logic_error if they are not neighbours.
int edge_towards(const abstraction::Triangulation& t, abstraction::TriangleId q,
                 abstraction::TriangleId to);

/// Where a robot going from `from` into `to` crosses: the midpoint of their shared edge.
abstraction::Point crossing_point(const abstraction::Triangulation& t, abstraction::TriangleId from,
                                  abstraction::TriangleId to);

/// The first system state of the crossing system that encodes "at the start point": states
/// 3|Q| + i, of which only i = T(x0) has edges.
inline std::uint32_t start_state_base(const abstraction::Triangulation& t) {
  return static_cast<std::uint32_t>(3 * t.num_triangles());
}

/// Where the robot is when in crossing-system state `state`: the midpoint of the edge it
/// entered by, or `start` for the start state.
abstraction::Point crossing_entry_point(const abstraction::Triangulation& t, std::uint32_t state,
                                        const abstraction::Point& start);

/// The diagnosis of a task without plan; `resumed` is the Büchi state when `b` is the
/// resumed automaton of a replan (its only initial state reads h(T(x0)) into `resumed`).
Diagnosis diagnose(const abstraction::Triangulation& t, const automata::Buchi& b,
                   const abstraction::Point& x0, std::optional<automata::StateId> resumed);

/// `b` restarted in state s at a start point in q0 (Algorithm 3, line 15): a copy of b with one
/// fresh initial state whose only edge reads exactly h(q0) into s, so that the product's first
/// step lands on (q0, s) — the label of q0 is not read a second time from s.
automata::Buchi resumed_automaton(const automata::Buchi& b, automata::StateId s,
                                  automata::Valuation letter_of_q0);

/// The valuation over b's propositions of triangle q's label.
automata::Valuation valuation_of_triangle(const abstraction::Triangulation& t,
                                          const automata::Buchi& b, abstraction::TriangleId q);

}  // namespace tlmp::planning::detail
