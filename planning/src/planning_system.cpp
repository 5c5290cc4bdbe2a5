// The system D the product is built over (Sec. V): the triangle FTS of Def. 2 for the `hops`
// cost, or the crossing system for the `length` cost; the translator options for a world; and
// the geometric helpers the plans' points come from.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry.hpp"
#include "tlmp/abstraction/fts.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::planning {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;

namespace detail {

std::string point_text(const ab::Point& x) {
  std::ostringstream out;
  out.precision(10);
  out << '(' << x.x() << ", " << x.y() << ')';
  return out.str();
}

ab::TriangleId locate_or_throw(const ab::Triangulation& t, const ab::Point& x) {
  if (!std::isfinite(x.x()) || !std::isfinite(x.y())) {
    throw std::invalid_argument("the point " + point_text(x) + " is not a finite point");
  }
  const ab::Location where = t.locate(x);
  if (!where.triangle) {
    throw std::invalid_argument("the point " + point_text(x) + " is not in the free space");
  }
  return *where.triangle;
}

ab::Point edge_midpoint(const ab::Triangulation& t, ab::TriangleId q, int k) {
  const ab::Triangle& triangle = t.triangle(q);
  const auto& v = t.vertices();
  return (v[triangle.vertex[(k + 1) % 3]] + v[triangle.vertex[(k + 2) % 3]]) / 2;
}

int edge_towards(const ab::Triangulation& t, ab::TriangleId q, ab::TriangleId to) {
  const ab::Triangle& triangle = t.triangle(q);
  for (int k = 0; k < 3; ++k) {
    if (triangle.neighbour[k] == to) return k;
  }
  throw std::logic_error("triangles " + std::to_string(q.value()) + " and " +
                         std::to_string(to.value()) + " share no edge");
}

ab::Point crossing_point(const ab::Triangulation& t, ab::TriangleId from, ab::TriangleId to) {
  return edge_midpoint(t, from, edge_towards(t, from, to));
}

ab::Point crossing_entry_point(const ab::Triangulation& t, std::uint32_t state,
                               const ab::Point& start) {
  if (state >= start_state_base(t)) return start;
  return edge_midpoint(t, ab::TriangleId(state / 3), static_cast<int>(state % 3));
}

au::Valuation valuation_of_triangle(const ab::Triangulation& t, const au::Buchi& b,
                                    ab::TriangleId q) {
  au::Valuation v = 0;
  for (std::uint32_t r : t.label_sets().at(t.triangle(q).label)) {
    if (const auto i = b.proposition_index(t.region_names().at(r))) v |= au::Valuation{1} << *i;
  }
  return v;
}

}  // namespace detail

namespace {

/// The crossing system of the `length` model (see plan.hpp): letters are those of the FTS,
/// edges and costs follow the triangle edges. Entering q' across its edge k' puts the robot at
/// that edge's midpoint; the step costs the distance from where it entered q.
au::LetteredSystem crossing_system(const ab::Triangulation& t, const au::LetteredSystem& fts,
                                   ab::TriangleId q0, const ab::Point& x0) {
  const std::uint32_t n = static_cast<std::uint32_t>(t.num_triangles());
  const std::uint32_t base = detail::start_state_base(t);
  const std::uint32_t num_states = base + q0.value() + 1;
  au::LetteredSystem s;
  s.letters = fts.letters;
  s.letter.resize(num_states);
  s.halt_cost.assign(num_states, 0.0);
  s.graph.offsets.assign(1, 0);
  s.graph.offsets.reserve(num_states + 1);
  s.graph.targets.reserve(fts.graph.num_edges() * 3 + 3);
  s.edge_cost.reserve(fts.graph.num_edges() * 3 + 3);

  auto add_state = [&](std::uint32_t state, ab::TriangleId q, const ab::Point& entry) {
    const ab::Triangle& triangle = t.triangle(q);
    for (int j = 0; j < 3; ++j) {
      const auto& next = triangle.neighbour[j];
      if (!next) continue;
      const int k_next = detail::edge_towards(t, *next, q);
      s.graph.targets.push_back(3 * next->value() + static_cast<std::uint32_t>(k_next));
      s.edge_cost.push_back((entry - detail::edge_midpoint(t, q, j)).norm());
    }
    s.graph.offsets.push_back(static_cast<std::uint32_t>(s.graph.targets.size()));
    s.letter[state] = fts.letter[q.index()];
    s.halt_cost[state] = (entry - triangle.centroid).norm();
  };

  for (std::uint32_t q = 0; q < n; ++q) {
    for (int k = 0; k < 3; ++k) {
      const ab::TriangleId id(q);
      add_state(3 * q + static_cast<std::uint32_t>(k), id, detail::edge_midpoint(t, id, k));
    }
  }
  // States 3|Q| + i for i < T(x0) are placeholders (no edges) that keep triangle_of a pure
  // function of the state; only 3|Q| + T(x0) is reachable.
  for (std::uint32_t i = 0; i < q0.value(); ++i) {
    s.graph.offsets.push_back(static_cast<std::uint32_t>(s.graph.targets.size()));
    s.letter[base + i] = fts.letter[i];
  }
  add_state(base + q0.value(), q0, x0);
  s.initial = {base + q0.value()};
  return s;
}

}  // namespace

au::TranslateOptions translate_options_for(const ab::Triangulation& t, logic::Formula phi) {
  au::TranslateOptions options;
  if (!t.disjoint_regions()) return options;
  std::vector<std::string> group;
  for (const logic::Formula& ap : phi.aps()) {
    const std::string& name = ap.ap_name();
    for (const std::string& region : t.region_names()) {
      if (region == name) {
        group.push_back(name);
        break;
      }
    }
  }
  if (group.size() >= 2) options.exclusive.push_back(std::move(group));
  return options;
}

au::LetteredSystem planning_system(const ab::Triangulation& t, const au::Buchi& b, ab::Point x0,
                                   CostModel cost) {
  const ab::TriangleId q0 = detail::locate_or_throw(t, x0);
  const ab::Fts fts(t, x0);
  au::LetteredSystem hops = au::lettered_system(fts, b);
  if (cost == CostModel::Hops) return hops;
  return crossing_system(t, hops, q0, x0);
}

ab::TriangleId triangle_of(const ab::Triangulation& t, CostModel cost,
                           std::uint32_t system_state) {
  if (cost == CostModel::Hops) return ab::TriangleId(system_state);
  const std::uint32_t base = detail::start_state_base(t);
  return ab::TriangleId(system_state >= base ? system_state - base : system_state / 3);
}

}  // namespace tlmp::planning
