#pragma once
/// \file
/// Private to the translator: the state-based Büchi automaton of the last stage as a plain index
/// graph, the degeneralisation that produces it and the simplifications applied to it.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "gba.hpp"
#include "support.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/translate.hpp"

namespace tlmp::automata::translate_detail {

struct BaEdge {
  Cube guard;
  std::uint32_t to = 0;
  friend bool operator==(const BaEdge&, const BaEdge&) = default;
};

struct BaGraph {
  std::vector<std::vector<BaEdge>> out;
  std::vector<bool> accepting;
  std::vector<std::uint32_t> initial;

  std::size_t num_states() const { return out.size(); }
  std::size_t num_edges() const;
};

/// Degeneralisation with a counter (GO Sec. 5): states (e, i), i counting the acceptance sets
/// seen in order since the last visit to the accepting level. The counter is planned per SCC
/// of the GBA: a non-accepting SCC needs none, in an accepting SCC only the sets missing from
/// some of its edges are counted, and the order of the sets and the level at which runs enter
/// are chosen to give the SCC the fewest copies. Throws TranslationLimit beyond
/// options.max_states states or the edge budget.
BaGraph degeneralize(const Gba& gba, const TranslateOptions& options);

/// GO Sec. 5's simplifications to a fixpoint: unreachable states and states that cannot reach
/// an accepting cycle removed, acceptance made canonical where it cannot matter, edges implied
/// by another edge to the same state removed (and cubes differing in one literal's sign
/// merged), bisimilar states merged, states on no cycle merged into states with the same
/// edges, and initial states that nothing enters merged when their self-loops agree.
void simplify_ba(BaGraph& ba, const Guards& guards);

/// Replaces initial states that nothing enters by a single fresh one with all their edges (a
/// set of initial states is a choice made once): fewer states when there are two or more.
void merge_unentered_initial_states(BaGraph& ba, const Guards& guards);

/// Makes one fresh initial state with the edges of all initial states (the others stay, as
/// ordinary states). More states at first, but simulation can then prune its edges to states
/// that other initial states' edges simulate (p0 U (p1 U p2) | p1 U (p2 U p0) | … shrinks to
/// two states).
void add_joint_initial_state(BaGraph& ba, const Guards& guards);

/// Reduction by direct simulation (simulation.cpp): mutually simulating states
/// merged, edges to "little brothers" and strictly simulated initial states dropped. Skipped
/// (false) when the automaton is too large for the quadratic relation. Returns whether it
/// changed ba.
bool reduce_by_simulation(BaGraph& ba, const Guards& guards);

/// When every state on a cycle of ba is accepting (a safety language), replaces ba by the
/// minimal deterministic automaton of its language (subset construction over the letters of
/// `num_props` propositions respecting the groups, then Moore's refinement; safety.cpp) if that
/// has fewer states. Skipped beyond 10 propositions or when the subset automaton grows past
/// 4 n + 16 states. Returns whether it changed ba.
bool minimize_safety(BaGraph& ba, std::size_t num_props, const Guards& guards);

}  // namespace tlmp::automata::translate_detail
