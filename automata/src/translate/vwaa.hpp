#pragma once
/// \file
/// Private to the translator: the very weak alternating automaton of Gastin & Oddoux (CAV 2001,
/// Sec. 3). States are temporal subformulas of the NNF formula (and the literals that X puts in
/// the future); a transition is a guard cube and a conjunction of successor states.

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "support.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/formula.hpp"

namespace tlmp::automata::translate_detail {

/// One transition (α, e) of δ(q). `marks` is q's acceptance bit when the transition is
/// accepting for q: for an until state (U, F, M) one that does not loop back to q (GO Sec. 4,
/// T_u), for a G F f state one that starts f (see build_vwaa); 0 otherwise.
struct VwaaTransition {
  Cube guard;
  std::uint64_t marks = 0;
  /// Offset of the successor set (Vwaa::words words) in Vwaa::pool.
  std::size_t successors = 0;
};

struct VwaaState {
  logic::Formula formula = logic::Formula::tt();
  /// The state's acceptance bit (one set per eventuality), 0 for the other states. The
  /// eventualities are states 0 … num_sets − 1, and state i owns bit i.
  std::uint64_t acceptance = 0;
  std::vector<VwaaTransition> transitions;
};

struct Vwaa {
  /// Words of a set of states.
  std::size_t words = 1;
  std::vector<VwaaState> states;
  /// The successor sets of all transitions, `words` words each.
  std::vector<std::uint64_t> pool;
  /// The initial configurations (the DNF of the formula over states), `words` words each.
  std::vector<std::vector<std::uint64_t>> initial;
  unsigned num_sets = 0;
  /// The eventualities u (U, F, M) that no other state on a cycle of the VWAA can bring back:
  /// a configuration containing one lies in a non-accepting SCC of the GBA (the configurations
  /// of a cycle through it all contain u, looping), so the marks of its edges cannot matter.
  std::uint64_t one_shot = 0;

  const std::uint64_t* successors(const VwaaTransition& t) const {
    return pool.data() + t.successors;
  }
};

/// Maps the atomic propositions of the formula to their bit in the proposition table.
using PropositionBits = std::unordered_map<logic::Formula, std::size_t>;

/// The VWAA of a formula in negation normal form, restricted to the states reachable from the
/// initial configurations, with dominated transitions removed. With `choice_states`, the
/// argument of X f is one state when f is a disjunction (or a conjunction with one), whose δ
/// is f's unfolding: the choice between the disjuncts waits for the next letter; without, X f
/// moves to one of f's DNF terms (GO's f̄). Either can give the smaller automaton.
/// Throws TranslationLimit beyond options.max_states states, beyond the edge budget, or beyond
/// 64 eventualities.
Vwaa build_vwaa(logic::Formula nnf, const PropositionBits& bits, const Guards& guards,
                const TranslateOptions& options, bool choice_states);

/// Whether some X in the formula has a disjunction in its argument (then build_vwaa's two forms
/// differ).
bool has_choice_under_next(logic::Formula nnf);

}  // namespace tlmp::automata::translate_detail
