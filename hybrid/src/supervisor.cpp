// The open-loop hybrid controller (Algorithms 1–2) and the closed-loop supervisor (Algorithm 3
// with Remark 1) under the adversary of Definition 1 (docs/hybrid.md, "Open loop, supervisor
// and adversary"): the options' checks and the two entry points. Both are one event loop over
// the Simulator, supervisor/execution.hpp; the supervisor tracks the set of Büchi states
// consistent with the labels it has seen (the D' convention: a transition reads the label of
// the triangle entered), and at every transition it sees either advances along the plan, or
// counts a divergence, checks Remark 1's violation condition through the planner, and replans
// from (T(x), s) for the cheapest tracked state s. The open loop is the same loop without the
// supervisor: a divergence ends it.

#include "tlmp/hybrid/supervisor.hpp"

#include <cmath>
#include <stdexcept>

#include "supervisor/common.hpp"
#include "supervisor/execution.hpp"

namespace tlmp::hybrid {

namespace {

void validate(const ExecutionOptions& options) {
  if (options.mode == SupervisionMode::Sampled &&
      (!(options.sample_dt > 0) || !std::isfinite(options.sample_dt))) {
    throw std::invalid_argument("ExecutionOptions: sample_dt must be a finite number > 0, got " +
                                detail::describe_time(options.sample_dt));
  }
  if (options.slow_down && options.mode != SupervisionMode::Sampled) {
    throw std::invalid_argument("ExecutionOptions: slow_down applies to sampled supervision only");
  }
  if (options.laps == 0) throw std::invalid_argument("ExecutionOptions: laps must be >= 1");
  if (!(options.max_time > 0) || std::isnan(options.max_time)) {
    throw std::invalid_argument("ExecutionOptions: max_time must be > 0, got " +
                                detail::describe_time(options.max_time));
  }
}

}  // namespace

ExecutionResult run_open_loop(const abstraction::Triangulation& t, const automata::Buchi& b,
                              const planning::Planner& planner, const Point& x0,
                              const ExecutionOptions& options) {
  ExecutionOptions open = options;
  open.mode = SupervisionMode::EventDriven;
  validate(open);
  return detail::Execution(t, b, planner, x0, open, false).run();
}

ExecutionResult run_closed_loop(const abstraction::Triangulation& t, const automata::Buchi& b,
                                const planning::Planner& planner, const Point& x0,
                                const ExecutionOptions& options, const AdversaryOptions& adversary) {
  validate(options);
  detail::Execution execution(t, b, planner, x0, options, true);
  execution.set_adversary(adversary);
  return execution.run();
}

}  // namespace tlmp::hybrid
