// Stage 3 of the translation: from the generalized automaton to a state-based Büchi automaton
// by a counter (Gastin & Oddoux, CAV 2001, Sec. 5), planned per SCC of the generalized
// automaton.

#include <algorithm>
#include <deque>
#include <limits>

#include "buchi_graph.hpp"

namespace tlmp::automata::translate_detail {

std::size_t BaGraph::num_edges() const {
  std::size_t n = 0;
  for (const auto& edges : out) n += edges.size();
  return n;
}

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

/// Planning the counter of an SCC compares a few choices by exploring the SCC's copies; beyond
/// this many GBA edges in the SCC the default plan is used.
constexpr std::size_t kPlanningBudget = 200'000;

/// How the counter runs inside one SCC of the GBA.
struct ComponentPlan {
  /// Non-trivial and its internal edges carry every mark: runs may stay in it.
  bool accepting = false;
  /// The acceptance sets missing from some internal edge, in counting order (the others are
  /// seen on every step and need no level). Levels are 0 … counted.size(), the last accepting.
  std::vector<std::uint64_t> counted;
  /// The level of the copies that runs entering the SCC (or starting in it) reach.
  std::uint32_t entry_level = 0;
};

/// The counter's step (GO Sec. 5): restart after the accepting level, then advance over the
/// sets in order as long as the edge carries them.
std::uint32_t advance(const ComponentPlan& plan, std::uint32_t level, std::uint64_t marks) {
  std::uint32_t j = level == plan.counted.size() ? 0 : level;
  while (j < plan.counted.size() && (marks & plan.counted[j]) != 0) ++j;
  return j;
}

class Degeneralizer {
 public:
  Degeneralizer(const Gba& gba, const TranslateOptions& options)
      : gba_(gba), options_(options), max_edges_(edge_limit(options)) {
    scc_ = strongly_connected(gba.out, [](const GbaEdge& e) { return e.to; });
    members_.resize(scc_.count);
    local_.resize(gba.out.size());
    for (std::uint32_t s = 0; s < gba.out.size(); ++s) {
      auto& m = members_[scc_.component[s]];
      local_[s] = static_cast<std::uint32_t>(m.size());
      m.push_back(s);
    }
  }

  BaGraph run() {
    plan_components();
    return explore();
  }

 private:
  void plan_components() {
    plans_.assign(scc_.count, ComponentPlan{});
    std::vector<std::uint64_t> any(scc_.count, 0);
    std::vector<std::uint64_t> every(scc_.count, gba_.all_marks());
    std::vector<bool> nontrivial(scc_.count, false);
    std::vector<std::size_t> inner_edges(scc_.count, 0);
    entries_.assign(scc_.count, {});
    std::vector<bool> is_entry(gba_.out.size(), false);
    for (std::uint32_t s : gba_.initial) is_entry[s] = true;
    for (std::size_t s = 0; s < gba_.out.size(); ++s) {
      const std::uint32_t c = scc_.component[s];
      for (const GbaEdge& e : gba_.out[s]) {
        if (scc_.component[e.to] != c) {
          is_entry[e.to] = true;
          continue;
        }
        nontrivial[c] = true;
        any[c] |= e.marks;
        every[c] &= e.marks;
        ++inner_edges[c];
      }
    }
    for (std::uint32_t s = 0; s < gba_.out.size(); ++s) {
      if (is_entry[s]) entries_[scc_.component[s]].push_back(s);
    }
    for (std::uint32_t c = 0; c < scc_.count; ++c) {
      ComponentPlan& plan = plans_[c];
      plan.accepting = nontrivial[c] && any[c] == gba_.all_marks();
      if (!plan.accepting) continue;
      for (unsigned k = 0; k < gba_.num_sets; ++k) {
        const std::uint64_t bit = std::uint64_t{1} << k;
        if ((every[c] & bit) == 0) plan.counted.push_back(bit);
      }
      plan.entry_level = static_cast<std::uint32_t>(plan.counted.size());
      if (!plan.counted.empty() && inner_edges[c] * (plan.counted.size() + 1) <= kPlanningBudget) {
        choose_plan(c);
      }
    }
  }

  /// Compares the orders ascending/descending and every uniform entry level by the number of
  /// copies the SCC gets, and keeps the smallest (the accepting entry level and the ascending
  /// order on ties). The counter's correctness does not depend on either choice: a run that
  /// stays in the SCC advances through every level iff it sees every set infinitely often.
  void choose_plan(std::uint32_t c) {
    ComponentPlan best = plans_[c];
    std::size_t best_size = copies_in(c, best, std::numeric_limits<std::size_t>::max());
    ComponentPlan candidate = best;
    for (int order = 0; order < 2; ++order) {
      if (order == 1) {
        if (candidate.counted.size() < 2) break;
        std::reverse(candidate.counted.begin(), candidate.counted.end());
      }
      for (std::uint32_t level = 0; level <= candidate.counted.size(); ++level) {
        candidate.entry_level = level;
        const std::size_t size = copies_in(c, candidate, best_size);
        if (size < best_size) {
          best_size = size;
          best = candidate;
        }
      }
    }
    plans_[c] = best;
  }

  /// The number of (state, level) copies of SCC c reachable inside it from its entries, or
  /// `bound` as soon as it reaches that.
  std::size_t copies_in(std::uint32_t c, const ComponentPlan& plan, std::size_t bound) const {
    const std::size_t levels = plan.counted.size() + 1;
    std::vector<bool> seen(members_[c].size() * levels, false);
    std::deque<std::pair<std::uint32_t, std::uint32_t>> queue;
    std::size_t count = 0;
    auto visit = [&](std::uint32_t s, std::uint32_t level) {
      const std::size_t key = local_[s] * levels + level;
      if (seen[key]) return;
      seen[key] = true;
      ++count;
      queue.emplace_back(s, level);
    };
    for (std::uint32_t s : entries_[c]) visit(s, plan.entry_level);
    while (!queue.empty() && count < bound) {
      const auto [s, level] = queue.front();
      queue.pop_front();
      for (const GbaEdge& e : gba_.out[s]) {
        if (scc_.component[e.to] == c) visit(e.to, advance(plan, level, e.marks));
      }
    }
    return std::min(count, bound);
  }

  BaGraph explore() {
    BaGraph ba;
    copies_.assign(gba_.out.size(), {});
    std::vector<std::pair<std::uint32_t, std::uint32_t>> origin;  // BA state → (s, level)
    auto state = [&](std::uint32_t s, std::uint32_t level) {
      auto& row = copies_[s];
      const ComponentPlan& plan = plans_[scc_.component[s]];
      if (row.empty()) row.assign(plan.counted.size() + 1, kNone);
      if (row[level] == kNone) {
        row[level] = static_cast<std::uint32_t>(ba.out.size());
        ba.out.emplace_back();
        ba.accepting.push_back(plan.accepting && level == plan.counted.size());
        origin.emplace_back(s, level);
        check_limit("Büchi automaton (degeneralisation)", "states", ba.out.size(),
                    options_.max_states, options_);
      }
      return row[level];
    };
    for (std::uint32_t s : gba_.initial) {
      const std::uint32_t b = state(s, plans_[scc_.component[s]].entry_level);
      if (std::find(ba.initial.begin(), ba.initial.end(), b) == ba.initial.end())
        ba.initial.push_back(b);
    }
    std::size_t edges = 0;
    for (std::uint32_t b = 0; b < ba.out.size(); ++b) {
      const auto [s, level] = origin[b];
      const std::uint32_t c = scc_.component[s];
      std::vector<BaEdge> out;
      out.reserve(gba_.out[s].size());
      for (const GbaEdge& e : gba_.out[s]) {
        const std::uint32_t ct = scc_.component[e.to];
        std::uint32_t target_level = plans_[ct].entry_level;
        if (ct == c) target_level = plans_[c].accepting ? advance(plans_[c], level, e.marks) : 0;
        out.push_back(BaEdge{e.guard, state(e.to, target_level)});
      }
      edges += out.size();
      check_limit("Büchi automaton (degeneralisation)", "edges", edges, max_edges_, options_);
      ba.out[b] = std::move(out);
    }
    return ba;
  }

  const Gba& gba_;
  const TranslateOptions& options_;
  const std::size_t max_edges_;
  Components scc_;
  std::vector<std::vector<std::uint32_t>> members_;
  std::vector<std::uint32_t> local_;  // a state's index among its SCC's members
  std::vector<std::vector<std::uint32_t>> entries_;
  std::vector<ComponentPlan> plans_;
  std::vector<std::vector<std::uint32_t>> copies_;
};

}  // namespace

BaGraph degeneralize(const Gba& gba, const TranslateOptions& options) {
  return Degeneralizer(gba, options).run();
}

}  // namespace tlmp::automata::translate_detail
