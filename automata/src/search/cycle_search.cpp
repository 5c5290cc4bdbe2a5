#include "cycle_search.hpp"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <queue>
#include <thread>
#include <utility>
#include <vector>

#include "common.hpp"

namespace tlmp::automata::search_detail {

namespace {

/// Threads for the cycle searches: SearchOptions::threads, or when it is 0 the machine's (at
/// most kMaxAutomaticThreads: each thread holds 12 bytes of scratch per product state), if the
/// searches are many and the product large enough to pay for starting them.
unsigned cycle_search_threads(const Product& a, std::size_t searches, const SearchOptions& options) {
  if (searches < 2) return 1;
  if (options.threads != 0) return static_cast<unsigned>(std::min<std::size_t>(options.threads, searches));
  constexpr std::size_t kWorthSharing = std::size_t{1} << 20;  // goals × states
  constexpr std::size_t kMaxAutomaticThreads = 8;
  if (searches * a.num_states() < kWorthSharing) return 1;
  return static_cast<unsigned>(std::clamp<std::size_t>(
      std::thread::hardware_concurrency(), 1, std::min(searches, kMaxAutomaticThreads)));
}

}  // namespace

std::vector<GoalBound> goal_bounds(const Product& a, const Sccs& sccs,
                                   const CsrGraph& predecessors, const EdgeCosts& costs,
                                   const std::vector<std::uint32_t>& cycle_goals,
                                   std::vector<std::uint32_t>* nearest) {
  std::vector<GoalBound> bounds(a.num_states());
  if (nearest != nullptr) {
    nearest->assign(a.num_states(), kNone);
    for (std::uint32_t g : cycle_goals) (*nearest)[g] = g;
  }
  for (std::uint32_t p = 0; p < a.num_states(); ++p) bounds[p] = {kInfinity, sccs.component[p]};
  if (costs.unit()) {
    std::vector<std::uint32_t> queue;
    queue.reserve(a.num_states());
    for (std::uint32_t g : cycle_goals) {
      bounds[g].distance = 0;
      queue.push_back(g);
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t u = queue[head];
      for (std::uint32_t v : predecessors.successors(u)) {
        if (bounds[v].distance == kInfinity) {
          bounds[v].distance = bounds[u].distance + 1;
          if (nearest != nullptr) (*nearest)[v] = (*nearest)[u];
          queue.push_back(v);
        }
      }
    }
    return bounds;
  }
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (std::uint32_t g : cycle_goals) {
    bounds[g].distance = 0;
    heap.emplace(0, g);
  }
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d > bounds[u].distance) continue;
    for (std::uint32_t v : predecessors.successors(u)) {
      const double nd = d + costs.edge(v, u);  // v may be a Start state: costs.edge prices it
      if (nd < bounds[v].distance) {
        bounds[v].distance = nd;
        if (nearest != nullptr) (*nearest)[v] = (*nearest)[u];
        heap.emplace(nd, v);
      }
    }
  }
  return bounds;
}

void find_goal_cycles(const Product& a, const Sccs& sccs, const EdgeCosts& costs,
                      const std::vector<GoalBound>& bounds,
                      const std::vector<std::uint32_t>& cycle_goals, const SearchOptions& options,
                      WorkBudget& budget, Policy& policy) {
  std::atomic<std::size_t> next_goal{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto worker = [&] {
    try {
      PathSearch cycles(a, &sccs, costs, budget, &bounds);
      while (!failed.load(std::memory_order_relaxed)) {
        const std::size_t i = next_goal.fetch_add(1, std::memory_order_relaxed);
        if (i >= cycle_goals.size()) break;
        const std::uint32_t g = cycle_goals[i];
        policy.own_cycle_cost[g] = cycles.cycle(g);
        policy.next[g] = ProductStateId(cycles.first_step());
        policy.cost[g] = options.beta * policy.own_cycle_cost[g];
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  const unsigned threads = cycle_search_threads(a, cycle_goals.size(), options);
  {
    std::vector<std::jthread> helpers;
    helpers.reserve(threads - 1);
    for (unsigned t = 1; t < threads; ++t) helpers.emplace_back(worker);
    worker();
  }  // the helpers join here
  if (error) std::rethrow_exception(error);
}
}  // namespace tlmp::automata::search_detail
