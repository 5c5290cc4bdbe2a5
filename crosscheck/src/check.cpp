// The checks of one formula: ltlcross's product and emptiness checks between tools, then the
// semantics oracle (logic::evaluate) on the words those checks produce and on random lasso
// words, which names the wrong translation; witnesses are shortened greedily.
#include "tlmp/crosscheck/check.hpp"

#include <algorithm>
#include <bit>
#include <random>
#include <utility>

#include "tlmp/automata/emptiness.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"

namespace tlmp::crosscheck {

namespace {

using automata::Buchi;
using automata::StateId;
using logic::Formula;
using logic::LassoWord;

std::string translation_name(const std::vector<Tool>& tools, const Translation& t) {
  return tools[t.tool].name + (t.negated ? " on ¬φ" : " on φ");
}

bool is_deterministic(const Buchi& a) {
  if (a.initial_states().size() > 1) return false;
  for (std::size_t s = 0; s < a.num_states(); ++s) {
    auto edges = a.out(StateId(static_cast<std::uint32_t>(s)));
    for (std::size_t i = 0; i < edges.size(); ++i) {
      for (std::size_t j = i + 1; j < edges.size(); ++j) {
        if ((edges[i].guard & edges[j].guard).satisfiable()) return false;
      }
    }
  }
  return true;
}

/// Collects problems, at most one per kind and wrong translation (the first witness found).
class Problems {
 public:
  Problems(const std::vector<Tool>& tools, FormulaCheck& check) : tools_(tools), check_(check) {}

  bool known(ProblemKind kind, std::size_t wrong) const {
    return std::ranges::any_of(check_.problems, [&](const Problem& p) {
      return p.kind == kind && p.wrong.size() == 1 && p.wrong.front() == wrong;
    });
  }

  /// `w` shows translation `wrong` disagreeing with the oracle: shorten it and record it.
  void wrong_on(ProblemKind kind, std::size_t wrong, const LassoWord& w, const std::string& why) {
    if (known(kind, wrong)) return;
    const Translation& t = check_.translations[wrong];
    const Buchi& a = *t.run.automaton;
    LassoWord shortest =
        shorten_witness(w, [&](const LassoWord& v) { return disagrees(a, t.formula, v); });
    const bool truth = logic::evaluate(t.formula, shortest);
    Problem p;
    p.kind = kind;
    p.wrong = {wrong};
    p.message = why + ": " + translation_name(tools_, t) + " is wrong: it " +
                (truth ? "rejects" : "accepts") + " " + logic::to_string(shortest) +
                ", where " + (t.negated ? "¬φ" : "φ") + " is " + (truth ? "true" : "false");
    p.witness = std::move(shortest);
    check_.problems.push_back(std::move(p));
  }

 private:
  const std::vector<Tool>& tools_;
  FormulaCheck& check_;
};

}  // namespace

std::string_view to_string(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::ToolFailure: return "failure";
    case ProblemKind::Product: return "product";
    case ProblemKind::Emptiness: return "emptiness";
    case ProblemKind::Oracle: return "oracle";
  }
  return "?";
}

AutomatonStats stats_of(const Buchi& a, unsigned acceptance_sets) {
  AutomatonStats s;
  s.states = a.num_states();
  s.edges = a.num_edges();
  s.acceptance_sets = acceptance_sets;
  s.deterministic = is_deterministic(a);
  const auto n = static_cast<unsigned>(a.propositions().size());
  for (std::size_t q = 0; q < a.num_states(); ++q) {
    for (const automata::Edge& e : a.out(StateId(static_cast<std::uint32_t>(q)))) {
      const unsigned free = n - static_cast<unsigned>(std::popcount(e.guard.pos | e.guard.neg));
      s.transitions += free >= 63 ? (std::uint64_t{1} << 62) : (std::uint64_t{1} << free);
    }
  }
  return s;
}

bool disagrees(const Buchi& a, Formula f, const LassoWord& w) {
  return automata::accepts(a, w) != logic::evaluate(f, w);
}

LassoWord shorten_witness(LassoWord w, const std::function<bool(const LassoWord&)>& still_wrong) {
  auto try_step = [&](LassoWord candidate) {
    if (candidate.cycle.empty() || !still_wrong(candidate)) return false;
    w = std::move(candidate);
    return true;
  };
  bool changed = true;
  while (changed) {
    changed = false;
    if (!w.prefix.empty()) {
      LassoWord c = w;
      c.prefix.clear();
      changed |= try_step(std::move(c));
    }
    for (std::size_t i = 0; i < w.prefix.size(); ++i) {
      LassoWord c = w;
      c.prefix.erase(c.prefix.begin() + static_cast<std::ptrdiff_t>(i));
      if (try_step(std::move(c))) {
        changed = true;
        --i;
      }
    }
    for (std::size_t i = 0; w.cycle.size() > 1 && i < w.cycle.size(); ++i) {
      LassoWord c = w;
      c.cycle.erase(c.cycle.begin() + static_cast<std::ptrdiff_t>(i));
      if (try_step(std::move(c))) {
        changed = true;
        --i;
      }
    }
    for (int part = 0; part < 2; ++part) {
      for (std::size_t i = 0; i < (part == 0 ? w.prefix : w.cycle).size(); ++i) {
        const logic::Letter letter = (part == 0 ? w.prefix : w.cycle)[i];
        for (const std::string& name : letter) {
          LassoWord c = w;
          (part == 0 ? c.prefix : c.cycle)[i].erase(name);
          changed |= try_step(std::move(c));
        }
      }
    }
  }
  return w;
}

FormulaCheck check_formula(Formula f, const std::vector<Tool>& tools, const CheckOptions& options,
                           std::size_t index) {
  FormulaCheck check;
  check.formula = f;
  const Formula negation = Formula::Not(f);
  for (std::size_t t = 0; t < tools.size(); ++t) {
    for (bool negated : {false, true}) {
      Translation tr;
      tr.tool = t;
      tr.negated = negated;
      tr.formula = negated ? negation : f;
      tr.run = run_tool(tools[t], tr.formula, options.timeout);
      if (tr.run.automaton) tr.stats = stats_of(*tr.run.automaton, tr.run.acceptance_sets);
      check.translations.push_back(std::move(tr));
    }
  }
  Problems problems(tools, check);
  std::vector<std::size_t> ok;
  for (std::size_t k = 0; k < check.translations.size(); ++k) {
    const Translation& tr = check.translations[k];
    if (tr.run.automaton) {
      ok.push_back(k);
      continue;
    }
    Problem p;
    p.kind = ProblemKind::ToolFailure;
    p.wrong = {k};
    p.message = translation_name(tools, tr) + ": " +
                (tr.run.message.empty() ? std::string(to_string(tr.run.status)) : tr.run.message);
    check.problems.push_back(std::move(p));
  }
  auto automaton = [&](std::size_t k) -> const Buchi& { return *check.translations[k].run.automaton; };
  auto negated = [&](std::size_t k) { return check.translations[k].negated; };

  // ltlcross's product check: L(A_i(φ)) ∩ L(A_j(¬φ)) = ∅; a common word satisfies exactly one of
  // φ and ¬φ, so the oracle says which of the two automata accepts it wrongly.
  for (std::size_t i : ok) {
    if (negated(i)) continue;
    for (std::size_t j : ok) {
      if (!negated(j)) continue;
      auto w = automata::intersection_witness(automaton(i), automaton(j));
      if (!w) continue;
      const std::size_t wrong = logic::evaluate(f, *w) ? j : i;
      problems.wrong_on(ProblemKind::Product, wrong, *w,
                        tools[check.translations[i].tool].name + "(φ) ⊗ " +
                            tools[check.translations[j].tool].name + "(¬φ) is non-empty");
    }
  }
  // ltlcross's emptiness check: A_i(φ) is empty iff A_j(φ) is; a word of the non-empty one
  // tells which is wrong.
  std::vector<std::optional<LassoWord>> word(check.translations.size());
  for (std::size_t k : ok) {
    if (auto lasso = automata::find_accepting_lasso(automaton(k))) {
      word[k] = automata::word_of(automaton(k), *lasso);
    }
  }
  for (std::size_t i : ok) {
    if (!word[i]) continue;
    const Translation& ti = check.translations[i];
    for (std::size_t j : ok) {
      if (word[j] || negated(j) != negated(i)) continue;
      const bool truth = logic::evaluate(ti.formula, *word[i]);
      problems.wrong_on(ProblemKind::Emptiness, truth ? j : i, *word[i],
                        tools[ti.tool].name + " is non-empty but " +
                            tools[check.translations[j].tool].name + " is empty");
    }
  }
  // The oracle on each automaton's own accepted word and on random lasso words.
  std::vector<std::string> aps;
  for (Formula p : f.aps()) aps.push_back(p.ap_name());
  std::mt19937_64 rng(options.seed * 0x9e3779b97f4a7c15ULL + index);
  std::vector<LassoWord> words;
  for (std::size_t n = 0; n < options.random_words; ++n) {
    words.push_back(logic::random_lasso_word(rng, aps, options.max_word_prefix, options.max_word_cycle));
  }
  for (std::size_t k : ok) {
    const Translation& t = check.translations[k];
    if (word[k] && disagrees(automaton(k), t.formula, *word[k])) {
      problems.wrong_on(ProblemKind::Oracle, k, *word[k], "its own accepted word");
      continue;
    }
    for (const LassoWord& w : words) {
      if (disagrees(automaton(k), t.formula, w)) {
        problems.wrong_on(ProblemKind::Oracle, k, w, "a random word");
        break;
      }
    }
  }
  return check;
}

}  // namespace tlmp::crosscheck
