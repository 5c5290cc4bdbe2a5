#include "checks.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"

namespace tlmp::automata::search_detail {

void bad_input(const std::string& what) {
  throw std::invalid_argument("product search: " + what);
}

namespace {

void check_cost(double c, const char* field, std::size_t i) {
  if (!(c >= 0) || !std::isfinite(c)) {
    bad_input(std::string("LetteredSystem::") + field + "[" + str(i) + "] = " + std::to_string(c) +
              " must be finite and nonnegative");
  }
}

/// Whether every target t satisfies low ≤ t < high: one unsigned comparison per edge, OR-ed
/// without an early exit, so that the compiler vectorises the scan.
bool edges_within(const std::vector<std::uint32_t>& targets, std::size_t low, std::size_t high) {
  if (low >= high) return targets.empty();
  const auto base = static_cast<std::uint32_t>(low);
  const auto width = static_cast<std::uint32_t>(high - low);
  std::uint32_t outside = 0;
  for (const std::uint32_t t : targets) outside |= static_cast<std::uint32_t>(t - base >= width);
  return outside == 0;
}

}  // namespace

void check_product_shape(const Product& a, const LetteredSystem& d) {
  const std::size_t n = a.num_states();
  if (a.graph.num_vertices() != n || a.buchi.size() != n) {
    bad_input("Product::graph has " + str(a.graph.num_vertices()) + " vertices and " +
              str(a.buchi.size()) + " Büchi states but there are " + str(n) + " states");
  }
  if (a.graph.offsets.empty() || a.graph.offsets.front() != 0 ||
      a.graph.offsets.back() != a.graph.targets.size()) {
    bad_input("Product::graph offsets do not run from 0 to the number of targets");
  }
  if (a.accepting.size() != n || a.halting.size() != n) {
    bad_input("Product::accepting and Product::halting must have one entry per state (" + str(n) +
              ")");
  }
  for (const ProductStateId p : a.initial) {
    if (p.index() >= n) bad_input("initial product state " + str(p.index()) + " of " + str(n));
  }
  const std::size_t system_states = d.graph.num_vertices();
  if (!d.edge_cost.empty() && d.edge_cost.size() != d.graph.num_edges()) {
    bad_input("LetteredSystem::edge_cost has " + str(d.edge_cost.size()) + " entries for " +
              str(d.graph.num_edges()) + " edges");
  }
  if (!d.halt_cost.empty() && d.halt_cost.size() != system_states) {
    bad_input("LetteredSystem::halt_cost has " + str(d.halt_cost.size()) + " entries for " +
              str(system_states) + " states");
  }
  if (!d.initial_cost.empty() && d.initial_cost.size() != d.initial.size()) {
    bad_input("LetteredSystem::initial_cost has " + str(d.initial_cost.size()) + " entries for " +
              str(d.initial.size()) + " initial states");
  }
  for (std::size_t i = 0; i < d.edge_cost.size(); ++i) check_cost(d.edge_cost[i], "edge_cost", i);
  for (std::size_t i = 0; i < d.halt_cost.size(); ++i) check_cost(d.halt_cost[i], "halt_cost", i);
  for (std::size_t i = 0; i < d.initial_cost.size(); ++i) {
    check_cost(d.initial_cost[i], "initial_cost", i);
  }
}


void check_system_state(const Product& a, const LetteredSystem& d, std::uint32_t p) {
  if (a.system[p] != kStart && a.system[p] >= d.graph.num_vertices()) {
    bad_input("product state " + str(p) + " has system state " + str(a.system[p]) +
              " but the LetteredSystem has " + str(d.graph.num_vertices()));
  }
}


void check_product(const Product& a, const LetteredSystem& d) {
  check_product_shape(a, d);
  const std::size_t n = a.num_states();
  // One OR-ed comparison per state without an early exit (vectorised); the search for the
  // culprit only when there is one.
  std::uint32_t decreases = 0;
  for (std::size_t p = 0; p < n; ++p) {
    decreases |= static_cast<std::uint32_t>(a.graph.offsets[p] > a.graph.offsets[p + 1]);
  }
  for (std::size_t p = 0; decreases != 0 && p < n; ++p) {
    if (a.graph.offsets[p] > a.graph.offsets[p + 1]) {
      bad_input("Product::graph offsets decrease at state " + str(p));
    }
  }
  const std::size_t system_states = d.graph.num_vertices();
  // build_product puts the Start states first: then "t is Start" is t < leading_starts, and
  // only other layouts need the per-state test in the edge loop below.
  std::size_t starts = 0;
  std::size_t leading_starts = 0;
  for (std::size_t p = 0; p < n; ++p) {
    if (a.system[p] == kStart) {
      if (starts++ == p) leading_starts = p + 1;
    } else if (a.system[p] >= system_states) {
      bad_input("product state " + str(p) + " has system state " + str(a.system[p]) +
                " but the LetteredSystem has " + str(system_states));
    }
  }
  const bool starts_lead = starts == leading_starts;
  if (starts_lead && edges_within(a.graph.targets, leading_starts, n)) return;
  // Some edge is bad (or Start states are interleaved): find it for the message.
  for (std::size_t e = 0; e < a.graph.targets.size(); ++e) {
    const std::uint32_t t = a.graph.targets[e];
    if (t >= n) bad_input("product edge " + str(e) + " targets state " + str(t) + " of " + str(n));
    if (starts_lead ? t < leading_starts : is_start(a, t)) {
      bad_input("product edge " + str(e) + " enters the Start state " + str(t) +
                " (nothing may enter Start)");
    }
  }
}

void check_sccs(const Product& a, const Sccs& sccs) {
  if (sccs.component.size() != a.num_states() || sccs.trivial.size() != sccs.count) {
    bad_input("the Sccs do not belong to this product (" + str(sccs.component.size()) +
              " components for " + str(a.num_states()) + " states)");
  }
  for (std::uint32_t c : sccs.component) {
    if (c >= sccs.count) bad_input("Sccs::component " + str(c) + " of " + str(sccs.count));
  }
}

void check_options(const SearchOptions& options) {
  if (!(options.beta >= 0) || !std::isfinite(options.beta)) {
    bad_input("SearchOptions::beta = " + std::to_string(options.beta) +
              " must be finite and nonnegative");
  }
}

}  // namespace tlmp::automata::search_detail
