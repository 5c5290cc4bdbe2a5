#pragma once
/// \file
/// Private to the translator: the transition-based generalized Büchi automaton of Gastin &
/// Oddoux (CAV 2001, Sec. 4), whose states are sets of VWAA states, with one acceptance set per
/// eventuality, and its simplifications (Sec. 4.2).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "support.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/translate.hpp"
#include "vwaa.hpp"

namespace tlmp::automata::translate_detail {

struct GbaEdge {
  Cube guard;
  std::uint32_t to = 0;
  std::uint64_t marks = 0;
  friend bool operator==(const GbaEdge&, const GbaEdge&) = default;
};

struct Gba {
  unsigned num_sets = 0;
  std::vector<std::vector<GbaEdge>> out;
  std::vector<std::uint32_t> initial;

  std::uint64_t all_marks() const {
    return num_sets == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << num_sets) - 1;
  }
  std::size_t num_edges() const;
};

/// The GBA of the VWAA (GO Sec. 4), built on the fly from the initial configurations: the
/// transitions of a set e are ⊗_{q ∈ e} δ(q), combined one state at a time, with contradictory
/// guards and dominated transitions dropped while combining (states absorbed by another state
/// of e left out, independent groups of states crossed without checks). A transition
/// (e, α, e') is in the set of an eventuality u when u ∉ e' or u's own part of it is accepting
/// for u (GO's T_u, with the witness taken from the combination itself: a transition that only
/// GO's existential witness would mark is dominated by the one built from the witness); the
/// marks of sets holding a one-shot eventuality (Vwaa::one_shot) are dropped, as they lie in
/// non-accepting SCCs. Successor sets without any transition are not created. Throws
/// TranslationLimit beyond options.max_states states or the edge budget.
Gba build_gba(const Vwaa& vwaa, const Guards& guards, const TranslateOptions& options);

/// GO Sec. 4.2 and SCC-based pruning, to a fixpoint: states that cannot reach an accepting
/// cycle removed, dominated transitions removed, states with the same future merged.
void simplify_gba(Gba& gba, const Guards& guards);

}  // namespace tlmp::automata::translate_detail
