#pragma once
/// \file
/// Private to the product search: the prices of A's edges (product_search.hpp's objective).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tlmp/automata/product.hpp"

#include "common.hpp"

namespace tlmp::automata::search_detail {

/// The prices of A's edges (product_search.hpp's objective: D's edge costs, the Start edges'
/// initial costs, the stutter loop's halt cost), looked up in D: a product edge p → p' moves D
/// from system[p] to system[p'].
class EdgeCosts {
 public:
  EdgeCosts(const Product& a, const LetteredSystem& d) : a_(a), d_(d) {
    if (!d.initial_cost.empty()) {
      initial_cost_of_.assign(d.graph.num_vertices(), kInfinity);
      for (std::size_t i = 0; i < d.initial.size(); ++i) {
        const std::uint32_t q0 = d.initial[i];
        if (q0 >= initial_cost_of_.size()) bad_input("LetteredSystem::initial " + str(q0));
        initial_cost_of_[q0] = std::min(initial_cost_of_[q0], d.initial_cost[i]);
      }
    }
    for (double c : d.edge_cost) {
      integral_ = integral_ && std::floor(c) == c && c <= kMaxBucketEdgeCost;
      max_edge_cost_ = std::max(max_edge_cost_, c);
    }
  }

  bool unit() const { return d_.edge_cost.empty(); }
  /// Every edge between D states costs an integer of at most kMaxBucketEdgeCost.
  bool integral() const { return integral_; }
  double max_edge_cost() const { return max_edge_cost_; }

  /// The cost of product edge p → p' (either kind).
  double edge(std::uint32_t p, std::uint32_t p2) const {
    return is_start(a_, p) ? start_edge(p2) : system_edge(p, p2);
  }

  /// p → p' with p not a Start state: the D edge system[p] → system[p'] (the cheapest one if D
  /// has parallel edges).
  double system_edge(std::uint32_t p, std::uint32_t p2) const {
    if (unit()) return 1;
    const std::uint32_t q = a_.system[p];
    const std::uint32_t q2 = a_.system[p2];
    double best = kInfinity;
    for (std::uint32_t e = d_.graph.first_edge(q); e < d_.graph.end_edge(q); ++e) {
      if (d_.graph.targets[e] == q2) best = std::min(best, d_.edge_cost[e]);
    }
    if (best == kInfinity) {
      bad_input("product edge " + str(p) + " -> " + str(p2) + " has no system edge " + str(q) +
                " -> " + str(q2));
    }
    return best;
  }

  /// (Start, s) → p': D' enters its initial state system[p'].
  double start_edge(std::uint32_t p2) const {
    if (initial_cost_of_.empty()) return 0;
    const double c = initial_cost_of_[a_.system[p2]];
    if (c == kInfinity) {
      bad_input("product edge from Start to " + str(p2) + ": system state " + str(a_.system[p2]) +
                " is not initial");
    }
    return c;
  }

  double halt(std::uint32_t p) const {
    return d_.halt_cost.empty() ? 0 : d_.halt_cost[a_.system[p]];
  }

 private:
  const Product& a_;
  const LetteredSystem& d_;
  /// Start → q costs per D state (empty: 0), so that a Start edge costs O(1).
  std::vector<double> initial_cost_of_;
  bool integral_ = true;
  double max_edge_cost_ = 1;
};
}  // namespace tlmp::automata::search_detail
