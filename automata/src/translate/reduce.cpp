// Simplifications of the final Büchi automaton (Gastin & Oddoux, CAV 2001, Sec. 5: redundant
// transitions, equivalent states, SCC-based pruning).

#include <algorithm>
#include <bit>
#include <map>
#include <tuple>

#include "buchi_graph.hpp"

namespace tlmp::automata::translate_detail {

namespace {

/// Keeps the states in `keep`, renumbered in order, in place; edges to dropped states go.
void restrict_to(BaGraph& ba, const std::vector<bool>& keep) {
  const std::size_t n = ba.out.size();
  const std::vector<std::uint32_t> id = restrict_states(ba.out, ba.initial, keep);
  for (std::size_t s = 0; s < n; ++s) {
    if (keep[s]) ba.accepting[id[s]] = ba.accepting[s];
  }
  ba.accepting.resize(ba.out.size());
}

/// Removes unreachable states and those that cannot reach an accepting cycle (SCC-based, GO
/// Sec. 5), and makes acceptance canonical where it cannot change the language: a state on no
/// cycle is non-accepting, and an SCC all of whose cycles meet an accepting state is accepting
/// throughout (both so that more states compare equal when merging).
bool prune(BaGraph& ba) {
  const std::size_t n = ba.out.size();
  const std::vector<bool> reachable = reachable_from(ba.out, ba.initial);
  const Components scc = strongly_connected(ba.out, [](const BaEdge& e) { return e.to; });
  std::vector<bool> nontrivial(scc.count, false);
  std::vector<bool> has_accepting(scc.count, false);
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t c = scc.component[s];
    if (ba.accepting[s]) has_accepting[c] = true;
    for (const BaEdge& e : ba.out[s]) {
      if (scc.component[e.to] == c) nontrivial[c] = true;
    }
  }
  // Cycles avoiding accepting states: SCCs of the non-accepting part of each SCC.
  std::vector<std::vector<std::uint32_t>> rejecting_succ(n);
  for (std::size_t s = 0; s < n; ++s) {
    if (ba.accepting[s]) continue;
    for (const BaEdge& e : ba.out[s]) {
      if (!ba.accepting[e.to] && scc.component[e.to] == scc.component[s]) {
        rejecting_succ[s].push_back(e.to);
      }
    }
  }
  const Components rejecting = strongly_connected(rejecting_succ);
  std::vector<bool> rejecting_cycle_in(rejecting.count, false);
  for (std::size_t s = 0; s < n; ++s) {
    for (std::uint32_t t : rejecting_succ[s]) {
      if (rejecting.component[t] == rejecting.component[s])
        rejecting_cycle_in[rejecting.component[s]] = true;
    }
  }
  std::vector<bool> weak_cycle(scc.count, false);  // some cycle of the SCC avoids F
  for (std::size_t s = 0; s < n; ++s) {
    if (!ba.accepting[s] && rejecting_cycle_in[rejecting.component[s]])
      weak_cycle[scc.component[s]] = true;
  }
  std::vector<std::vector<std::uint32_t>> members(scc.count);
  for (std::uint32_t s = 0; s < n; ++s) members[scc.component[s]].push_back(s);
  std::vector<bool> useful(scc.count, false);
  for (std::uint32_t c = 0; c < scc.count; ++c) {
    bool u = nontrivial[c] && has_accepting[c];
    for (std::uint32_t s : members[c]) {
      for (const BaEdge& e : ba.out[s]) u = u || useful[scc.component[e.to]];
    }
    useful[c] = u;
  }
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t c = scc.component[s];
    if (!nontrivial[c]) {
      ba.accepting[s] = false;
    } else if (has_accepting[c] && !weak_cycle[c]) {
      ba.accepting[s] = true;
    }
  }
  std::vector<bool> keep(n);
  for (std::size_t s = 0; s < n; ++s) keep[s] = reachable[s] && useful[scc.component[s]];
  if (std::all_of(keep.begin(), keep.end(), [](bool k) { return k; })) return false;
  restrict_to(ba, keep);
  return true;
}

/// Keeps an antichain of cubes under implication: a cube implying another is redundant.
void drop_implied(std::vector<Cube>& cubes, const Guards& guards) {
  thread_local std::vector<Cube> kept;
  kept.clear();
  for (Cube c : cubes) {
    bool redundant = false;
    for (Cube k : kept) redundant = redundant || guards.implies(c, k);
    if (redundant) continue;
    std::erase_if(kept, [&](Cube k) { return guards.implies(k, c); });
    kept.push_back(c);
  }
  cubes.assign(kept.begin(), kept.end());
}

/// x & l | x & !l = x: merges one pair of cubes that differ only in the sign of one literal.
bool merge_adjacent(std::vector<Cube>& cubes) {
  for (std::size_t a = 0; a < cubes.size(); ++a) {
    for (std::size_t b = a + 1; b < cubes.size(); ++b) {
      const Cube x = cubes[a];
      const Cube y = cubes[b];
      const std::uint64_t flip = x.pos ^ y.pos;
      if (std::popcount(flip) != 1 || flip != (x.neg ^ y.neg)) continue;
      cubes[a] = Cube{x.pos & ~flip, x.neg & ~flip};
      cubes.erase(cubes.begin() + static_cast<std::ptrdiff_t>(b));
      return true;
    }
  }
  return false;
}

/// Edges to one state: drops those whose guard implies another's (GO Sec. 5's redundant
/// transitions) and merges adjacent cubes, so that equal guard sets get equal edge lists.
void simplify_edges(std::vector<BaEdge>& edges, const Guards& guards) {
  if (edges.size() < 2) return;
  std::sort(edges.begin(), edges.end(), [](const BaEdge& a, const BaEdge& b) {
    return std::tie(a.to, a.guard) < std::tie(b.to, b.guard);
  });
  // In place: a group of edges to one target never grows, so the write position stays behind
  // the read position (this runs for every state in every refinement round: no allocation).
  thread_local std::vector<Cube> cubes;
  std::size_t write = 0;
  for (std::size_t i = 0; i < edges.size();) {
    const std::uint32_t to = edges[i].to;
    std::size_t j = i;
    cubes.clear();
    for (; j < edges.size() && edges[j].to == to; ++j) cubes.push_back(edges[j].guard);
    if (cubes.size() > 1) {
      drop_implied(cubes, guards);
      while (merge_adjacent(cubes)) drop_implied(cubes, guards);
      std::sort(cubes.begin(), cubes.end());
    }
    for (Cube c : cubes) edges[write++] = BaEdge{c, to};
    i = j;
  }
  edges.resize(write);
}

/// Merges bisimilar states: the coarsest partition where states of a block agree on acceptance
/// and on their (guard, block of target) pairs, after redundant pairs are dropped (LTL2BA's
/// merging of states with equal transitions, iterated to the fixpoint). Returns whether some
/// states were merged.
bool merge_bisimilar(BaGraph& ba, const Guards& guards, Signatures& sigs) {
  const std::size_t n = ba.out.size();
  std::vector<std::uint32_t> cls(n);
  for (std::size_t s = 0; s < n; ++s) cls[s] = ba.accepting[s] ? 1 : 0;
  const bool both =
      std::find(ba.accepting.begin(), ba.accepting.end(), true) != ba.accepting.end() &&
      std::find(ba.accepting.begin(), ba.accepting.end(), false) != ba.accepting.end();
  std::size_t num_classes = both ? 2 : 1;
  std::vector<BaEdge> sig_edges;
  std::vector<std::uint32_t> next;
  for (;;) {
    sigs.clear();
    sigs.reserve(n, n + 3 * ba.num_edges());
    for (std::size_t s = 0; s < n; ++s) {
      sig_edges = ba.out[s];
      for (BaEdge& e : sig_edges) e.to = cls[e.to];
      simplify_edges(sig_edges, guards);
      sigs.begin();
      sigs.add(cls[s]);
      for (const BaEdge& e : sig_edges) {
        sigs.add(e.to);
        sigs.add(e.guard.pos);
        sigs.add(e.guard.neg);
      }
    }
    const std::size_t count = sigs.classify(next);
    const bool stable = count == num_classes;
    std::swap(cls, next);
    num_classes = count;
    if (stable) break;
  }
  if (num_classes == n) return false;
  BaGraph out;
  out.out.resize(num_classes);
  out.accepting.assign(num_classes, false);
  std::vector<bool> done(num_classes, false);
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t c = cls[s];
    if (done[c]) continue;
    done[c] = true;
    std::vector<BaEdge> edges = std::move(ba.out[s]);
    for (BaEdge& e : edges) e.to = cls[e.to];
    simplify_edges(edges, guards);
    out.out[c] = std::move(edges);
    out.accepting[c] = ba.accepting[s];
  }
  for (std::uint32_t s : ba.initial) {
    if (std::find(out.initial.begin(), out.initial.end(), cls[s]) == out.initial.end()) {
      out.initial.push_back(cls[s]);
    }
  }
  ba = std::move(out);
  return true;
}

/// Merges a state that lies on no cycle into a state with exactly the same edges, whatever
/// their acceptance: a run can pass the transient state once only (a run through the merged
/// state twice along redirected edges would be a cycle through the transient state in the
/// original automaton), so acceptance changes at one position at most.
bool merge_transient(BaGraph& ba, Signatures& sigs) {
  const std::size_t n = ba.out.size();
  const Components scc = strongly_connected(ba.out, [](const BaEdge& e) { return e.to; });
  std::vector<bool> on_cycle(scc.count, false);
  for (std::size_t s = 0; s < n; ++s) {
    for (const BaEdge& e : ba.out[s]) {
      if (scc.component[e.to] == scc.component[s]) on_cycle[scc.component[s]] = true;
    }
  }
  sigs.clear();
  sigs.reserve(n, 3 * ba.num_edges());
  for (std::uint32_t s = 0; s < n; ++s) {
    sigs.begin();
    for (const BaEdge& e : ba.out[s]) {
      sigs.add(e.to);
      sigs.add(e.guard.pos);
      sigs.add(e.guard.neg);
    }
  }
  std::vector<std::uint32_t> same_edges;
  const std::size_t groups = sigs.classify(same_edges);
  // Representatives: states on a cycle first, so that transient states join them.
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  std::vector<std::uint32_t> representative(groups, kNone);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::uint32_t s = 0; s < n; ++s) {
      if (on_cycle[scc.component[s]] == (pass == 0) && representative[same_edges[s]] == kNone) {
        representative[same_edges[s]] = s;
      }
    }
  }
  std::vector<std::uint32_t> target(n);
  bool merged = false;
  for (std::uint32_t s = 0; s < n; ++s) {
    target[s] = s;
    if (on_cycle[scc.component[s]]) continue;
    const std::uint32_t r = representative[same_edges[s]];
    if (r != s) {
      target[s] = r;
      merged = true;
    }
  }
  if (!merged) return false;
  for (auto& edges : ba.out) {
    for (BaEdge& e : edges) e.to = target[e.to];
  }
  std::vector<std::uint32_t> initial;
  for (std::uint32_t s : ba.initial) {
    if (std::find(initial.begin(), initial.end(), target[s]) == initial.end())
      initial.push_back(target[s]);
  }
  ba.initial = std::move(initial);
  std::vector<bool> keep(n);
  for (std::uint32_t s = 0; s < n; ++s) keep[s] = target[s] == s;
  restrict_to(ba, keep);
  return true;
}

/// Merges initial states that nothing else enters and whose self-loops and acceptance are the
/// same: a run of the merged state loops some steps, as each of them can, then leaves as one
/// of them does (or loops forever, accepted as in each), so its language is their union.
/// (F G a & … | F G b & …: every term of the initial DNF waits on a true self-loop.)
bool merge_waiting_initial_states(BaGraph& ba) {
  const std::size_t n = ba.out.size();
  std::vector<bool> entered(n, false);
  for (std::size_t s = 0; s < n; ++s) {
    for (const BaEdge& e : ba.out[s]) {
      if (e.to != s) entered[e.to] = true;
    }
  }
  // Key: acceptance and the self-loop guards (edges are sorted by simplify_edges).
  std::map<std::vector<std::uint64_t>, std::vector<std::uint32_t>> groups;
  for (std::uint32_t s : ba.initial) {
    if (entered[s]) continue;
    std::vector<std::uint64_t> key{ba.accepting[s] ? 1u : 0u};
    for (const BaEdge& e : ba.out[s]) {
      if (e.to == s) key.insert(key.end(), {e.guard.pos, e.guard.neg});
    }
    groups[key].push_back(s);
  }
  std::vector<std::uint32_t> target(n);
  for (std::uint32_t s = 0; s < n; ++s) target[s] = s;
  bool merged = false;
  for (const auto& [key, members] : groups) {
    for (std::size_t i = 1; i < members.size(); ++i) {
      const std::uint32_t s = members[i];
      target[s] = members[0];
      for (const BaEdge& e : ba.out[s]) {
        if (e.to != s) ba.out[members[0]].push_back(e);
      }
      merged = true;
    }
  }
  if (!merged) return false;
  std::vector<std::uint32_t> initial;
  for (std::uint32_t s : ba.initial) {
    if (std::find(initial.begin(), initial.end(), target[s]) == initial.end()) {
      initial.push_back(target[s]);
    }
  }
  ba.initial = std::move(initial);
  std::vector<bool> keep(n);
  for (std::uint32_t s = 0; s < n; ++s) keep[s] = target[s] == s;
  restrict_to(ba, keep);
  return true;
}

}  // namespace

void simplify_ba(BaGraph& ba, const Guards& guards) {
  // Each step can only enable the others by removing or merging states.
  Signatures sigs;  // reused: its arena is large for large automata
  for (bool changed = true; changed;) {
    changed = prune(ba);
    for (auto& out : ba.out) simplify_edges(out, guards);
    changed = merge_bisimilar(ba, guards, sigs) || changed;
    changed = merge_transient(ba, sigs) || changed;
    changed = merge_waiting_initial_states(ba) || changed;
  }
}

void merge_unentered_initial_states(BaGraph& ba, const Guards& guards) {
  std::vector<bool> entered(ba.out.size(), false);
  for (const auto& edges : ba.out) {
    for (const BaEdge& e : edges) entered[e.to] = true;
  }
  std::vector<std::uint32_t> unentered;
  for (std::uint32_t s : ba.initial) {
    if (!entered[s]) unentered.push_back(s);
  }
  if (unentered.size() < 2) return;
  // The fresh state is visited once, so its acceptance is irrelevant.
  std::vector<BaEdge> edges;
  for (std::uint32_t s : unentered) edges.insert(edges.end(), ba.out[s].begin(), ba.out[s].end());
  const auto fresh = static_cast<std::uint32_t>(ba.out.size());
  ba.out.push_back(std::move(edges));
  ba.accepting.push_back(false);
  std::vector<std::uint32_t> initial{fresh};
  for (std::uint32_t s : ba.initial) {
    if (entered[s]) initial.push_back(s);
  }
  ba.initial = std::move(initial);
  std::vector<bool> keep(ba.out.size(), true);
  for (std::uint32_t s : unentered) keep[s] = false;
  restrict_to(ba, keep);
  simplify_edges(ba.out[ba.initial.front()], guards);
}

void add_joint_initial_state(BaGraph& ba, const Guards& guards) {
  std::vector<BaEdge> edges;
  for (std::uint32_t s : ba.initial) edges.insert(edges.end(), ba.out[s].begin(), ba.out[s].end());
  simplify_edges(edges, guards);
  ba.out.push_back(std::move(edges));
  ba.accepting.push_back(false);  // visited once: its acceptance is irrelevant
  ba.initial = {static_cast<std::uint32_t>(ba.out.size() - 1)};
}

}  // namespace tlmp::automata::translate_detail
