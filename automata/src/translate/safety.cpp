// The last reduction for safety languages: when every state of the Büchi automaton that lies on
// a cycle is accepting, every infinite run is accepting, so the automaton accepts exactly the
// labels of its infinite runs (a safety language, after pruning every state has one). Such a
// language has a unique minimal deterministic automaton with every state accepting: the subset
// construction over the letters, then Moore's partition refinement. Simulation only merges and
// prunes what is already there; the minimal automaton can be smaller (G((p0 & p1 & !p2 & X p2)
// -> X(p3 | X(!p1 | p3))) needs three states, not four).

#include <algorithm>
#include <map>
#include <vector>

#include "buchi_graph.hpp"

namespace tlmp::automata::translate_detail {

namespace {

/// Beyond this many propositions the letters are too many to enumerate cheaply.
constexpr std::size_t kMaxLetterPropositions = 10;

/// Every state on a cycle is accepting (then every infinite run is accepting).
bool every_cycle_accepting(const BaGraph& ba) {
  const Components scc = strongly_connected(ba.out, [](const BaEdge& e) { return e.to; });
  std::vector<bool> on_cycle(scc.count, false);
  std::vector<std::size_t> size(scc.count, 0);
  for (std::size_t s = 0; s < ba.num_states(); ++s) ++size[scc.component[s]];
  for (std::size_t s = 0; s < ba.num_states(); ++s) {
    for (const BaEdge& e : ba.out[s]) {
      if (e.to == s) on_cycle[scc.component[s]] = true;
    }
  }
  for (std::size_t s = 0; s < ba.num_states(); ++s) {
    const std::uint32_t c = scc.component[s];
    if ((on_cycle[c] || size[c] > 1) && !ba.accepting[s]) return false;
  }
  return true;
}

/// The letters over `num_props` propositions that respect the exclusive groups, as the cubes
/// of exactly one letter each, normalised.
std::vector<Cube> letters(std::size_t num_props, const Guards& guards) {
  std::vector<Cube> out;
  const std::uint64_t all = (std::uint64_t{1} << num_props) - 1;
  for (std::uint64_t v = 0; v <= all; ++v) {
    const Cube c = guards.conj(Cube::top(), Cube{v, ~v & all});
    if (c.satisfiable()) out.push_back(c);
  }
  return out;
}

}  // namespace

bool minimize_safety(BaGraph& ba, std::size_t num_props, const Guards& guards) {
  const std::size_t n = ba.num_states();
  if (n < 2 || num_props > kMaxLetterPropositions || !every_cycle_accepting(ba)) return false;
  const std::vector<Cube> sigma = letters(num_props, guards);
  // Subset construction; a subset is a sorted vector of states, the empty one is left out.
  std::map<std::vector<std::uint32_t>, std::uint32_t> index;
  std::vector<std::vector<std::uint32_t>> subsets;
  std::vector<std::vector<std::int64_t>> delta;  // delta[d][letter]: target subset or -1
  std::vector<std::uint32_t> start(ba.initial.begin(), ba.initial.end());
  std::sort(start.begin(), start.end());
  start.erase(std::unique(start.begin(), start.end()), start.end());
  index.emplace(start, 0);
  subsets.push_back(start);
  // The minimal automaton is at most as large as the subset automaton; a subset automaton much
  // larger than ba rarely minimises below it, and would cost too much.
  const std::size_t budget = 4 * n + 16;
  for (std::size_t d = 0; d < subsets.size(); ++d) {
    std::vector<std::int64_t> row(sigma.size(), -1);
    for (std::size_t l = 0; l < sigma.size(); ++l) {
      std::vector<std::uint32_t> next;
      for (std::uint32_t s : subsets[d]) {
        for (const BaEdge& e : ba.out[s]) {
          if (guards.implies(sigma[l], e.guard)) next.push_back(e.to);
        }
      }
      if (next.empty()) continue;
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      auto [it, fresh] = index.try_emplace(next, static_cast<std::uint32_t>(subsets.size()));
      if (fresh) {
        if (subsets.size() >= budget) return false;
        subsets.push_back(std::move(next));
      }
      row[l] = it->second;
    }
    delta.push_back(std::move(row));
  }
  // Moore's refinement: all states accepting, a missing transition goes to the rejecting sink.
  const std::size_t m = subsets.size();
  std::vector<std::uint32_t> cls(m, 0);
  std::size_t classes = 1;
  for (;;) {
    std::map<std::vector<std::int64_t>, std::uint32_t> signature;
    std::vector<std::uint32_t> next(m);
    for (std::size_t d = 0; d < m; ++d) {
      std::vector<std::int64_t> sig{cls[d]};
      for (std::int64_t t : delta[d]) sig.push_back(t < 0 ? -1 : cls[static_cast<std::size_t>(t)]);
      next[d] = signature.try_emplace(std::move(sig), static_cast<std::uint32_t>(signature.size()))
                    .first->second;
    }
    const bool stable = signature.size() == classes;
    cls = std::move(next);
    classes = signature.size();
    if (stable) break;
  }
  if (classes >= n) return false;
  BaGraph out;
  out.out.resize(classes);
  out.accepting.assign(classes, true);
  std::vector<bool> done(classes, false);
  for (std::size_t d = 0; d < m; ++d) {
    if (done[cls[d]]) continue;
    done[cls[d]] = true;
    for (std::size_t l = 0; l < sigma.size(); ++l) {
      if (delta[d][l] >= 0) out.out[cls[d]].push_back(BaEdge{sigma[l], cls[static_cast<std::size_t>(delta[d][l])]});
    }
  }
  out.initial.push_back(cls[0]);
  ba = std::move(out);
  return true;
}

}  // namespace tlmp::automata::translate_detail
