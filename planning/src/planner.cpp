// The Planner: Algorithm 1 (product D' × B, its SCCs) and Algorithm 2 (the optimal lasso)
// once, plus the feedback policy that Algorithm 3 reads its replans from.
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "geometry.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::planning {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void check_options(const PlanOptions& options) {
  if (!std::isfinite(options.beta) || options.beta < 0) {
    std::ostringstream message;
    message << "the cycle weight beta must be a finite number >= 0, not " << options.beta;
    throw std::invalid_argument(message.str());
  }
}

au::SearchOptions search_options(const PlanOptions& options) {
  au::SearchOptions search;
  search.beta = options.beta;
  search.max_cycle_work = options.max_cycle_work;
  search.threads = options.threads;
  search.optimal = options.optimal;
  return search;
}

/// Relative weight of the tie-breaking cost per step of the length model (see
/// prefer_fewer_steps).
constexpr double kStepTieBreak = 1e-10;

/// In the midpoint model a U-turn (crossing an edge and straight back) costs 0, so optimal
/// lassos come in families that differ by such detours, and the search would return one of them
/// at random (by state id). A cost of 1e-10 × the mean crossing length per step makes it return
/// the one with the fewest steps; the plan's costs are then recomputed exactly from its points,
/// and it is optimal to within that tie-breaking cost per step.
void prefer_fewer_steps(au::LetteredSystem& s) {
  if (s.edge_cost.empty()) return;
  double total = 0;
  for (double c : s.edge_cost) total += c;
  const double epsilon = kStepTieBreak * total / static_cast<double>(s.edge_cost.size());
  for (double& c : s.edge_cost) c += epsilon;
}

double polyline_length(const std::vector<PlanStep>& steps, std::size_t first, std::size_t end) {
  double length = 0;
  for (std::size_t i = first + 1; i < end; ++i) length += (steps[i].point - steps[i - 1].point).norm();
  return length;
}

/// The exact Euclidean costs of a length-model plan, from its points (Plan's layout).
void set_length_costs(Plan& plan, double beta) {
  if (plan.halts) {
    plan.prefix_cost = polyline_length(plan.prefix, 0, plan.prefix.size());
    plan.cycle_cost = (plan.cycle.front().point - plan.prefix.back().point).norm();
  } else {
    std::vector<PlanStep> run = plan.prefix;
    run.push_back(plan.cycle.front());
    plan.prefix_cost = polyline_length(run, 0, run.size());
    std::vector<PlanStep> lap = plan.cycle;
    lap.push_back(plan.cycle.front());
    plan.cycle_cost = polyline_length(lap, 0, lap.size());
  }
  plan.cost = plan.prefix_cost + beta * plan.cycle_cost;
}

/// One product with what is read off it: the part of Algorithm 1 after the translation.
struct Search {
  au::LetteredSystem system;
  au::Product product;
  std::optional<au::Sccs> sccs;  ///< only when the policy needs them (au::needs_sccs)
  au::Policy policy;
  double seconds_product = 0;
  double seconds_search = 0;
};

Search run_search(const ab::Triangulation& t, const au::Buchi& b, const ab::Point& x0,
                  const PlanOptions& options) {
  Search s;
  auto start = Clock::now();
  s.system = planning_system(t, b, x0, options.cost);
  if (options.cost == CostModel::Length) prefer_fewer_steps(s.system);
  s.product = au::build_product(s.system, b, options.product);
  s.seconds_product = seconds_since(start);
  start = Clock::now();
  if (au::needs_sccs(s.product)) {
    s.sccs = au::strongly_connected_components(s.product.graph);
    s.policy = au::feedback_policy(s.product, s.system, *s.sccs, search_options(options));
  } else {
    s.policy = au::halting_policy(s.product, s.system, search_options(options));
  }
  s.seconds_search = seconds_since(start);
  return s;
}

std::size_t policy_bytes(const au::Policy& policy) {
  return policy.next.capacity() * sizeof(au::ProductStateId) +
         policy.cost.capacity() * sizeof(double) +
         policy.own_cycle_cost.capacity() * sizeof(double);
}

PlanStats stats_of(const ab::Triangulation& t, const au::Buchi& b, const Search& s) {
  PlanStats stats;
  stats.triangles = t.num_triangles();
  for (const ab::Triangle& triangle : t.triangles()) {
    for (const auto& neighbour : triangle.neighbour) stats.fts_edges += neighbour ? 1 : 0;
  }
  stats.buchi_states = b.num_states();
  stats.product_states = s.product.num_states();
  stats.product_edges = s.product.num_edges();
  stats.halting_states = s.product.num_halting();
  if (s.sccs) stats.sccs = s.sccs->count;
  stats.full_product_states = t.num_triangles() * b.num_states() + b.initial_states().size();
  stats.memory_bytes = s.product.memory_bytes() + policy_bytes(s.policy);
  stats.cycle_work = s.policy.cycle_work;
  stats.seconds_product = s.seconds_product;
  stats.seconds_search = s.seconds_search;
  return stats;
}

/// The plan of a product lasso: product states become (triangle, Büchi state, point) steps
/// (see Plan for the layout of halting plans and for the points).
Plan plan_of_steps(const ab::Triangulation& t, CostModel cost, const au::Product& a,
                   const au::ProductLasso& lasso, const ab::Point& start) {
  Plan plan;
  plan.satisfiable = true;
  plan.halts = lasso.halts;
  plan.cost = lasso.cost;
  plan.prefix_cost = lasso.prefix_cost;
  plan.cycle_cost = lasso.cycle_cost;
  auto step_at = [&](au::ProductStateId p, std::optional<ab::TriangleId> previous) {
    const std::uint32_t state = a.system[p.index()];
    PlanStep step;
    step.triangle = triangle_of(t, cost, state);
    step.buchi = au::StateId(a.buchi[p.index()]);
    if (cost == CostModel::Length) {
      step.point = detail::crossing_entry_point(t, state, start);
    } else {
      step.point = previous ? detail::crossing_point(t, *previous, step.triangle) : start;
    }
    return step;
  };
  std::optional<ab::TriangleId> previous;
  std::optional<au::ProductStateId> last;
  for (const au::ProductStateId p : lasso.prefix) {
    if (a.system[p.index()] == au::Product::kStart) continue;
    plan.prefix.push_back(step_at(p, previous));
    previous = plan.prefix.back().triangle;
    last = p;
  }
  if (lasso.cycle.empty()) throw std::logic_error("best_lasso returned a lasso without cycle");
  if (lasso.halts) {
    // The goal is entered by the prefix, then the stutter loop keeps the robot in it.
    const au::ProductStateId g = lasso.cycle.front();
    if (last != g) plan.prefix.push_back(step_at(g, previous));
    PlanStep stop = plan.prefix.back();
    stop.point = t.triangle(stop.triangle).centroid;
    plan.cycle.push_back(stop);
    return plan;
  }
  const std::size_t m = lasso.cycle.size();
  for (std::size_t i = 0; i < m; ++i) {
    const ab::TriangleId before = triangle_of(t, cost, a.system[lasso.cycle[(i + m - 1) % m].index()]);
    plan.cycle.push_back(step_at(lasso.cycle[i], before));
  }
  return plan;
}

Plan plan_of_lasso(const ab::Triangulation& t, CostModel cost, const au::Product& a,
                   const au::ProductLasso& lasso, const ab::Point& start, double beta) {
  Plan plan = plan_of_steps(t, cost, a, lasso, start);
  if (cost == CostModel::Length) set_length_costs(plan, beta);
  return plan;
}

}  // namespace

struct Planner::Impl {
  const ab::Triangulation* t = nullptr;
  au::Buchi b;
  ab::Point x0 = ab::Point::Zero();
  PlanOptions options;
  Search search;
  Plan plan;

  /// The product states standing for (q, s): one in the hops model, one per entry in the
  /// length model.
  std::vector<au::ProductStateId> states_of(ab::TriangleId q, au::StateId s) const {
    std::vector<au::ProductStateId> states;
    if (q.index() >= t->num_triangles() || s.index() >= b.num_states()) return states;
    const au::Product& a = search.product;
    auto add = [&](std::uint32_t system_state) {
      if (system_state >= a.system_states) return;
      if (const auto p = a.find(system_state, s)) states.push_back(*p);
    };
    if (options.cost == CostModel::Hops) {
      add(q.value());
    } else {
      for (std::uint32_t k = 0; k < 3; ++k) add(3 * q.value() + k);
      add(detail::start_state_base(*t) + q.value());
    }
    return states;
  }

  /// A plan from (T(x), s) on a product built for it (the automaton resumed in s).
  Plan fresh_plan(const ab::Point& x, ab::TriangleId q, au::StateId s,
                  const PlanOptions& plan_options, bool with_diagnosis = true) const {
    const au::Buchi resumed =
        detail::resumed_automaton(b, s, detail::valuation_of_triangle(*t, b, q));
    Search fresh = run_search(*t, resumed, x, plan_options);
    const auto start = Clock::now();
    const auto lasso = au::best_lasso(fresh.product, fresh.system, fresh.policy,
                                      search_options(plan_options));
    Plan result;
    if (lasso) result = plan_of_lasso(*t, plan_options.cost, fresh.product, *lasso, x, plan_options.beta);
    fresh.seconds_search += seconds_since(start);
    result.stats = stats_of(*t, b, fresh);
    if (!lasso && with_diagnosis) result.diagnosis = detail::diagnose(*t, resumed, x, s);
    return result;
  }
};

Planner::Planner(const ab::Triangulation& t, const au::Buchi& b, ab::Point x0,
                 const PlanOptions& options)
    : impl_(std::make_unique<Impl>()) {
  check_options(options);
  detail::locate_or_throw(t, x0);
  impl_->t = &t;
  impl_->b = b;
  impl_->x0 = x0;
  impl_->options = options;
  impl_->search = run_search(t, b, x0, options);
  Search& s = impl_->search;
  const auto start = Clock::now();
  const auto lasso = au::best_lasso(s.product, s.system, s.policy, search_options(options));
  if (lasso) impl_->plan = plan_of_lasso(t, options.cost, s.product, *lasso, x0, options.beta);
  s.seconds_search += seconds_since(start);
  impl_->plan.stats = stats_of(t, b, s);
  if (!lasso) impl_->plan.diagnosis = detail::diagnose(t, b, x0, std::nullopt);
}

Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

const Plan& Planner::plan() const { return impl_->plan; }

Plan Planner::replan(ab::Point x, au::StateId s) const {
  const Impl& m = *impl_;
  if (s.index() >= m.b.num_states()) {
    throw std::invalid_argument("replan: Büchi state " + std::to_string(s.value()) +
                                " does not exist (the automaton has " +
                                std::to_string(m.b.num_states()) + " states)");
  }
  const ab::TriangleId q = detail::locate_or_throw(*m.t, x);
  if (m.options.cost == CostModel::Hops) {
    if (const auto p = m.search.product.find(q.value(), s)) {
      // (T(x), s) was reached from x0: the policy already knows the optimal lasso from it.
      const auto start = Clock::now();
      const auto lasso = au::best_lasso(m.search.product, m.search.system, m.search.policy,
                                        search_options(m.options), *p);
      Plan result;
      if (lasso) result = plan_of_lasso(*m.t, m.options.cost, m.search.product, *lasso, x, m.options.beta);
      result.stats = m.plan.stats;
      result.stats.seconds_product = 0;
      result.stats.seconds_search = seconds_since(start);
      if (!lasso) {
        const au::Buchi resumed =
            detail::resumed_automaton(m.b, s, detail::valuation_of_triangle(*m.t, m.b, q));
        result.diagnosis = detail::diagnose(*m.t, resumed, x, s);
      }
      return result;
    }
  }
  return m.fresh_plan(x, q, s, m.options);
}

std::optional<PlanStep> Planner::next_step(ab::TriangleId q, au::StateId s) const {
  const Impl& m = *impl_;
  const au::Policy& policy = m.search.policy;
  std::optional<au::ProductStateId> best;
  for (const au::ProductStateId p : m.states_of(q, s)) {
    if (policy.can_accept(p) && (!best || policy.cost[p.index()] < policy.cost[best->index()])) {
      best = p;
    }
  }
  if (!best) return std::nullopt;
  const au::ProductStateId next = policy.next[best->index()];
  const au::Product& a = m.search.product;
  PlanStep step;
  if (next == *best) {
    step.triangle = q;
    step.buchi = s;
    step.point = m.t->triangle(q).centroid;
    return step;
  }
  const std::uint32_t state = a.system[next.index()];
  step.triangle = triangle_of(*m.t, m.options.cost, state);
  step.buchi = au::StateId(a.buchi[next.index()]);
  step.point = m.options.cost == CostModel::Length
                   ? detail::crossing_entry_point(*m.t, state, m.x0)
                   : detail::crossing_point(*m.t, q, step.triangle);
  return step;
}

bool Planner::can_accept(ab::TriangleId q, au::StateId s) const {
  const Impl& m = *impl_;
  if (q.index() >= m.t->num_triangles() || s.index() >= m.b.num_states()) return false;
  const std::vector<au::ProductStateId> states = m.states_of(q, s);
  if (!states.empty()) {
    for (const au::ProductStateId p : states) {
      if (m.search.policy.can_accept(p)) return true;
    }
    return false;
  }
  // Not reached from x0: decide it on a product of its own (the cost model does not matter).
  PlanOptions hops = m.options;
  hops.cost = CostModel::Hops;
  return m.fresh_plan(m.t->triangle(q).centroid, q, s, hops, false).satisfiable;
}

const au::Product& Planner::product() const { return impl_->search.product; }
const au::Policy& Planner::policy() const { return impl_->search.policy; }
const au::LetteredSystem& Planner::system() const { return impl_->search.system; }

}  // namespace tlmp::planning
