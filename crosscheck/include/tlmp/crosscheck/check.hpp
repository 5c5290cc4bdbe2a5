#pragma once
/// \file
/// The cross-check of translators on one formula (ltlcross's checks, plus the semantics oracle
/// logic::evaluate, which tells which tool is wrong): every tool translates φ and ¬φ; every
/// product A_i(φ) ⊗ A_j(¬φ) must be empty, every A_i(φ) non-empty exactly when the others are,
/// and every automaton must agree with the oracle on random lasso words.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/crosscheck/tool.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/semantics.hpp"

namespace tlmp::crosscheck {

/// Settings of a cross-check.
struct CheckOptions {
  std::chrono::milliseconds timeout{10'000};  ///< per tool run
  std::size_t random_words = 64;  ///< oracle words per automaton (over the formula's propositions)
  std::size_t max_word_prefix = 4;
  std::size_t max_word_cycle = 4;
  std::uint64_t seed = 0;  ///< for the oracle's words (mixed with the formula's index)
};

/// Size and shape of one automaton (ltlcross's statistics).
struct AutomatonStats {
  std::size_t states = 0;
  std::size_t edges = 0;        ///< edges with their cube guards
  std::uint64_t transitions = 0;  ///< letter transitions: edges times the letters of each guard
  unsigned acceptance_sets = 0;
  bool deterministic = false;
};

/// One translation: which tool, which formula (φ or ¬φ), and how it went.
struct Translation {
  std::size_t tool = 0;
  bool negated = false;
  logic::Formula formula = logic::Formula::tt();
  ToolRun run;
  std::optional<AutomatonStats> stats;  ///< when the run succeeded
};

/// What a problem is about.
enum class ProblemKind {
  ToolFailure,   ///< the tool did not give an automaton (RunStatus other than Ok)
  Product,       ///< A_i(φ) ⊗ A_j(¬φ) is not empty
  Emptiness,     ///< A_i(φ) is empty but A_j(φ) is not
  Oracle,        ///< the automaton disagrees with logic::evaluate on a random word
};

/// ltlcross's names: failure, product, emptiness, oracle.
std::string_view to_string(ProblemKind kind);

/// One disagreement or failure, with the guilty translations named.
struct Problem {
  ProblemKind kind = ProblemKind::ToolFailure;
  /// The translations found wrong (indices into FormulaCheck::translations).
  std::vector<std::size_t> wrong;
  /// A word on which every translation in `wrong` disagrees with the oracle, shortened
  /// greedily (letters and propositions dropped while the disagreement stays); none for a
  /// failure.
  std::optional<logic::LassoWord> witness;
  std::string message;  ///< one line for a person
};

/// Everything checked on one formula.
struct FormulaCheck {
  logic::Formula formula = logic::Formula::tt();
  std::vector<Translation> translations;  ///< tool t: 2t for φ, 2t + 1 for ¬φ
  std::vector<Problem> problems;
};

/// Translates `f` and `!f` with every tool and runs the checks. `index` seeds the oracle's
/// words, so a run is reproducible formula by formula whatever the order of the work.
FormulaCheck check_formula(logic::Formula f, const std::vector<Tool>& tools,
                           const CheckOptions& options, std::size_t index = 0);

/// Statistics of an automaton (as a tool printed it: `acceptance_sets` is from the run).
AutomatonStats stats_of(const automata::Buchi& a, unsigned acceptance_sets);

/// Does `a` disagree with the oracle on `w` for `f`?
bool disagrees(const automata::Buchi& a, logic::Formula f, const logic::LassoWord& w);

/// `w` made shorter while `still_wrong` holds: drops prefix letters, cycle letters (keeping at
/// least one) and propositions of letters, one at a time, until no step keeps it.
logic::LassoWord shorten_witness(logic::LassoWord w,
                                 const std::function<bool(const logic::LassoWord&)>& still_wrong);

}  // namespace tlmp::crosscheck
