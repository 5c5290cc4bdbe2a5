#pragma once
/// \file
/// Emptiness of Büchi automata with witnesses (paper Sec. IV-D) and language utilities.

#include <cstddef>
#include <optional>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/graph.hpp"
#include "tlmp/logic/semantics.hpp"

namespace tlmp::automata {

/// An accepting lasso of an automaton: the run prefix[0] … prefix[k-1] cycle[0] … cycle[m-1]
/// cycle[0] …, with prefix[0] (or cycle[0] if the prefix is empty) initial, some cycle state
/// accepting, and letters[i] the letter read on the i-th step (prefix steps first, then the m
/// cycle steps, the last from cycle[m-1] back to cycle[0]).
struct Lasso {
  std::vector<StateId> prefix;
  std::vector<StateId> cycle;
  std::vector<Valuation> prefix_letters;
  std::vector<Valuation> cycle_letters;
};

/// Strongly connected components of the automaton's state graph (edges regardless of guards):
/// the CSR Tarjan of graph.hpp on the edges in `out` order, every state assigned, components
/// numbered in reverse topological order (a component's successors have smaller numbers).
Sccs strongly_connected_components(const Buchi& a);

/// Non-empty iff a reachable non-trivial SCC (one with an edge inside) holds an accepting state;
/// the witness is a lasso through such a state. Tarjan-based.
std::optional<Lasso> find_accepting_lasso(const Buchi& a);

/// The same question by nested depth-first search (Courcoubetis, Vardi, Wolper, Yannakakis, as
/// in SPIN), iterative; an independent algorithm used to cross-check the first in tests.
std::optional<Lasso> find_accepting_lasso_ndfs(const Buchi& a);

/// Checks that `lasso` is an accepting run of `a` (initial start, edges exist with guards
/// matching the letters, letters within a's alphabet, an accepting state on the cycle).
bool is_accepting_lasso(const Buchi& a, const Lasso& lasso);

/// The word read along the lasso, as sets of proposition names.
logic::LassoWord word_of(const Buchi& a, const Lasso& lasso);

/// Does `a` accept the ultimately periodic word `w`? (Product of `a` with the lasso's positions,
/// then emptiness.) Names `a` does not know are ignored. Throws std::invalid_argument if the
/// cycle is empty.
bool accepts(const Buchi& a, const logic::LassoWord& w);

/// Emptiness of a transition-based generalised Büchi automaton, decided directly: L(a) ≠ ∅ iff
/// a reachable SCC holds, among the edges inside it, one edge of every acceptance set (with no
/// set, iff a reachable non-trivial SCC exists). No degeneralisation, so no state blow-up.
bool is_empty(const Tgba& a);

/// The state-based Büchi automaton of a generalised one (the counter construction of Gastin and
/// Oddoux 2001): states (q, i) where i < k is the next set awaited; an edge advances i past
/// every set it carries in order, and a state entered when i wraps past k - 1 is an accepting
/// copy (q, k). Only the reachable part is built, states numbered in discovery order; k = 0
/// gives every state accepting. Throws std::length_error beyond
/// kMaxDegeneralizedStates states.
Buchi degeneralize(const Tgba& a);

/// degeneralize refuses results with more states than this.
inline constexpr std::size_t kMaxDegeneralizedStates = 4'000'000;

/// A word accepted by both automata, or nothing when L(a) ∩ L(b) = ∅ (product with acceptance
/// tracking over the union of the proposition tables).
std::optional<logic::LassoWord> intersection_witness(const Buchi& a, const Buchi& b);

}  // namespace tlmp::automata
