// LTL → Büchi translation after Gastin & Oddoux, "Fast LTL to Büchi automata translation"
// (CAV 2001), the algorithm of LTL2BA: formula → very weak alternating automaton (Sec. 3,
// vwaa.cpp) → transition-based generalized Büchi automaton (Sec. 4, gba.cpp)
// → Büchi automaton (Sec. 5, degeneralize.cpp), simplifying at every stage
// (reduce.cpp), then a reduction by direct simulation (simulation.cpp).

#include "tlmp/automata/translate.hpp"

#include <algorithm>
#include <bit>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include "buchi_graph.hpp"
#include "gba.hpp"
#include "support.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/rewrite.hpp"
#include "vwaa.hpp"

namespace tlmp::automata {

namespace {

using logic::Formula;
using logic::Op;
using namespace translate_detail;

/// The formula as the stages see it, with its proposition table and guard algebra.
struct Prepared {
  Formula nnf = Formula::tt();
  std::vector<std::string> propositions;
  PropositionBits bits;
  Guards guards;
};

/// Puts recurrences in the form the VWAA has a one-state construction for (G F f, see
/// vwaa.cpp), on the NNF:
/// - G(f1 & … & e & …) = G(f1 & …) & G e: G distributes over &, and the simplifier merges G's
///   (G F a & G F b becomes G(F a & F b)) because that shrinks the formula;
/// - for a pure eventuality e (e ≡ F e, Etessami–Holzmann), G e = G F e, and inside G F:
///   G F(F f) = G F(X f) = G F f, G F(f U g) = G F g, G F(f M g) = G F(f & g),
///   G F(f & e) = G F f & G F e (e ≡ F e holds at every position if infinitely often), and
///   G F(f | e) = G F(f | g) when G F e = G F g. So G(p0 & X F(p1 & X F p2)) becomes
///   G p0 & G F p1 & G F p2.
/// - G(f | u) = G f | u and F(f & u) = F f & u when u is both eventual and universal.
/// The eventuality rules are simplifications and follow TranslateOptions::simplify_formula;
/// splitting off G F conjuncts is always done.
class RecurrenceForm {
 public:
  explicit RecurrenceForm(bool eventualities) : eventualities_(eventualities) {}

  Formula operator()(Formula f) {
    if (f.num_children() == 0) return f;
    if (auto it = memo_.find(f); it != memo_.end()) return it->second;
    std::vector<Formula> children;
    for (Formula c : f.children()) children.push_back((*this)(c));
    Formula g = Formula::make(f.op(), children);
    if (eventualities_ && (g.is(Op::Globally) || g.is(Op::Finally))) g = pull_prefix_independent(g);
    if (g.is(Op::Globally)) g = split_globally(g);
    if (eventualities_ && g.is(Op::And)) g = absorb_in_disjuncts(g);
    memo_.emplace(f, g);
    return g;
  }

 private:
  /// G(f | u) = G f | u and F(f & u) = F f & u for a u both eventual and universal (its truth
  /// does not depend on the position, e.g. G F a, F G a), so that G and F act on f alone.
  static Formula pull_prefix_independent(Formula g) {
    const Op inner = g.is(Op::Globally) ? Op::Or : Op::And;
    const Formula body = g.child(0);
    if (g.is(Op::Finally) && body.is(Op::Or)) {
      // F(x | y) = F x | F y, where it lets a disjunct pull its prefix-independent part out.
      std::vector<Formula> disjuncts;
      bool pulled = false;
      for (Formula c : body.children()) {
        const Formula f = pull_prefix_independent(Formula::F(c));
        pulled = pulled || f != Formula::F(c);
        disjuncts.push_back(f);
      }
      return pulled ? Formula::Or(disjuncts) : g;
    }
    if (!body.is(inner)) return g;
    std::vector<Formula> independent;
    std::vector<Formula> rest;
    for (Formula c : body.children()) {
      (c.is_eventual() && c.is_universal() ? independent : rest).push_back(c);
    }
    if (independent.empty() || rest.empty()) return g;
    const Formula pulled =
        g.is(Op::Globally) ? Formula::G(Formula::Or(rest)) : Formula::F(Formula::And(rest));
    independent.push_back(pulled);
    return inner == Op::Or ? Formula::Or(independent) : Formula::And(independent);
  }

  /// s & ((c & d) | e) = s & (d | e) when s ⇒ c: conjuncts of a disjunct that a sibling of
  /// the disjunction implies are dropped (F a & F b & ((F a & F G c) | (F b & F G d)) becomes
  /// F a & F b & (F G c | F G d), where the pulled-out F's of the line above meet their twins).
  Formula absorb_in_disjuncts(Formula g) {
    std::vector<Formula> children(g.children().begin(), g.children().end());
    bool changed = false;
    for (std::size_t i = 0; i < children.size(); ++i) {
      if (!children[i].is(Op::Or)) continue;
      auto implied = [&](Formula c) {
        for (std::size_t j = 0; j < children.size(); ++j) {
          if (j != i && logic::implies(children[j], c)) return true;
        }
        return false;
      };
      std::vector<Formula> disjuncts;
      for (Formula d : children[i].children()) {
        if (!d.is(Op::And)) {
          disjuncts.push_back(d);
          continue;
        }
        std::vector<Formula> kept;
        for (Formula c : d.children()) {
          if (!implied(c)) kept.push_back(c);
        }
        changed = changed || kept.size() != d.num_children();
        disjuncts.push_back(Formula::And(kept));
      }
      children[i] = Formula::Or(disjuncts);
      // A disjunction left with prefix-independent disjuncts only (F G a | F G !a) is simplified
      // again, then put in this form again: it may now be valid (G F a | G F !a) or merge
      // (F(G a | G !a) waits in one state where two disjuncts start two automata).
      const bool independent =
          std::all_of(disjuncts.begin(), disjuncts.end(),
                      [](Formula d) { return d.is_eventual() && d.is_universal(); });
      if (independent && !resimplifying_) {
        resimplifying_ = true;
        children[i] = (*this)(logic::simplify(children[i]));
        resimplifying_ = false;
      }
    }
    return changed ? Formula::And(children) : g;
  }

  Formula split_globally(Formula g) {
    const Formula body = g.child(0);
    std::vector<Formula> conjuncts;
    if (body.is(Op::And)) {
      conjuncts.assign(body.children().begin(), body.children().end());
    } else {
      conjuncts.push_back(body);
    }
    std::vector<Formula> parts;
    std::vector<Formula> rest;
    for (Formula c : conjuncts) {
      if (c.is(Op::Finally) || (eventualities_ && c.is_eventual())) {
        for (Formula r : recurrence_parts(c)) parts.push_back(Formula::G(Formula::F(r)));
      } else if (const Formula pulled = pull_prefix_independent(Formula::G(c));
                 eventualities_ && pulled != Formula::G(c)) {
        parts.push_back(pulled);
      } else {
        rest.push_back(c);
      }
    }
    if (parts.empty()) return g;
    if (!rest.empty()) parts.push_back(Formula::G(Formula::And(rest)));
    return Formula::And(parts);
  }

  /// Formulas r1 … rk with G F f = G F r1 & … & G F rk.
  std::vector<Formula> recurrence_parts(Formula f) {
    if (!eventualities_) return {f.is(Op::Finally) ? f.child(0) : f};
    switch (f.op()) {
      case Op::Finally:
      case Op::Next:
        return recurrence_parts(f.child(0));
      case Op::Until:
        return recurrence_parts(f.child(1));
      case Op::StrongRelease:
        return recurrence_parts(Formula::And({f.child(0), f.child(1)}));
      case Op::And: {
        std::vector<Formula> parts;
        std::vector<Formula> rest;
        for (Formula c : f.children()) {
          if (c.is_eventual()) {
            for (Formula r : recurrence_parts(c)) parts.push_back(r);
          } else {
            rest.push_back(c);
          }
        }
        if (!rest.empty()) parts.push_back(Formula::And(rest));
        return parts;
      }
      case Op::Or: {
        std::vector<Formula> disjuncts;
        for (Formula c : f.children()) {
          std::vector<Formula> r = c.is_eventual() ? recurrence_parts(c) : std::vector<Formula>{};
          disjuncts.push_back(r.size() == 1 ? r[0] : c);
        }
        return {Formula::Or(disjuncts)};
      }
      default:
        return {f};
    }
  }

  bool eventualities_;
  bool resimplifying_ = false;
  std::unordered_map<Formula, Formula> memo_;
};

Prepared prepare(Formula f, const TranslateOptions& options) {
  Prepared p;
  for (Formula ap : f.aps()) p.propositions.push_back(ap.ap_name());
  for (const auto& group : options.exclusive) {
    for (const std::string& name : group) {
      if (std::find(p.propositions.begin(), p.propositions.end(), name) == p.propositions.end()) {
        p.propositions.push_back(name);
      }
    }
  }
  if (p.propositions.size() > kMaxPropositions) {
    throw TranslationLimit("LTL translation stopped: the formula and the exclusive groups have " +
                           std::to_string(p.propositions.size()) +
                           " atomic propositions, more than the " +
                           std::to_string(kMaxPropositions) + " a guard can hold");
  }
  for (std::size_t i = 0; i < p.propositions.size(); ++i) {
    p.bits.emplace(Formula::ap(p.propositions[i]), i);
  }
  std::vector<std::uint64_t> groups;
  for (const auto& group : options.exclusive) {
    std::uint64_t mask = 0;
    for (const std::string& name : group) {
      const auto it = std::find(p.propositions.begin(), p.propositions.end(), name);
      mask |= std::uint64_t{1} << static_cast<std::size_t>(it - p.propositions.begin());
    }
    if (std::popcount(mask) > 1) groups.push_back(mask);
  }
  p.guards = Guards(groups);
  const Formula simplified = options.simplify_formula ? logic::simplify(f) : f;
  p.nnf = RecurrenceForm(options.simplify_formula)(logic::to_nnf(simplified));
  return p;
}

/// The generalized automaton of one form of the VWAA (see build_vwaa), simplified, with the
/// number of states its construction explored.
struct Generalized {
  Gba gba;
  std::size_t vwaa_states = 0;
  std::size_t explored = 0;
};

Generalized generalized(const Prepared& p, const TranslateOptions& options, bool choice_states) {
  const Vwaa vwaa = build_vwaa(p.nnf, p.bits, p.guards, options, choice_states);
  Generalized g{build_gba(vwaa, p.guards, options), vwaa.states.size(), 0};
  g.explored = g.gba.out.size();
  simplify_gba(g.gba, p.guards);
  return g;
}

/// Rounds of simulation reduction and the simplifications it enables (each round shrinks the
/// automaton or stops; the bound only guards against a slow tail of tiny gains).
constexpr int kSimulationRounds = 8;

void reduce(BaGraph& ba, const Prepared& p, const TranslateOptions& options) {
  if (options.simulation) {
    for (int round = 0; round < kSimulationRounds && reduce_by_simulation(ba, p.guards); ++round) {
      simplify_ba(ba, p.guards);
    }
  }
  merge_unentered_initial_states(ba, p.guards);
}

bool fewer_states(const BaGraph& a, const BaGraph& b) {
  return std::pair(a.num_states(), a.num_edges()) < std::pair(b.num_states(), b.num_edges());
}

/// The joint initial state is tried up to this size (it doubles the cost of the reduction).
constexpr std::size_t kJointInitialLimit = 2'000;

/// The Büchi automaton of a simplified generalized one (GO Sec. 5, then simulation), with the
/// initial states as they are or joined into one, whichever has fewer states.
BaGraph buchi_of(const Gba& gba, const Prepared& p, const TranslateOptions& options,
                 TranslationStats* stats) {
  BaGraph ba = degeneralize(gba, options);
  simplify_ba(ba, p.guards);
  if (stats != nullptr) stats->ba_states_before_simulation = ba.num_states();
  const bool try_joint =
      options.simulation && ba.initial.size() > 1 && ba.num_states() <= kJointInitialLimit;
  BaGraph joint;
  if (try_joint) {
    joint = ba;
    add_joint_initial_state(joint, p.guards);
    simplify_ba(joint, p.guards);
  }
  reduce(ba, p, options);
  if (try_joint) {
    reduce(joint, p, options);
    // On a tie, one initial state (what a never claim needs).
    if (joint.num_states() <= ba.num_states()) ba = std::move(joint);
  }
  if (options.simulation && minimize_safety(ba, p.propositions.size(), p.guards)) {
    simplify_ba(ba, p.guards);
  }
  return ba;
}

void record(TranslationStats* stats, const Generalized& g) {
  if (stats == nullptr) return;
  stats->vwaa_states = g.vwaa_states;
  stats->gba_states = g.gba.out.size();
  stats->gba_edges = g.gba.num_edges();
  stats->gba_sets = g.gba.num_sets;
}

/// Both forms of the VWAA are tried when X has a disjunction under it (build_vwaa): delaying
/// the choice shrinks G(x -> X(y | z)) patterns a lot and grows others a little. The second
/// construction may explore at most this many times the states of the first (plus a margin),
/// so that trying it never costs much more than the first.
constexpr std::size_t kSecondFormBudget = 2;
constexpr std::size_t kSecondFormMargin = 200;

template <class Result, class Build>
Result best_of_both_forms(const Prepared& p, const TranslateOptions& options, Build build,
                          bool (*smaller)(const Result&, const Result&)) {
  if (!has_choice_under_next(p.nnf)) return build(options, true);
  std::optional<Result> maybe_first;
  try {
    maybe_first = build(options, true);
  } catch (const TranslationLimit&) {
    // Within the limits the other form may still fit; if not, its error is as good.
    return build(options, false);
  }
  Result first = std::move(*maybe_first);
  TranslateOptions bounded = options;
  bounded.max_states =
      std::min(options.max_states, kSecondFormBudget * first.explored + kSecondFormMargin);
  try {
    Result second = build(bounded, false);
    if (smaller(second, first)) return second;
  } catch (const TranslationLimit&) {
    // The other form is much larger: keep the first.
  }
  return first;
}

struct BuchiResult {
  BaGraph ba;
  TranslationStats stats;
  std::size_t explored = 0;
};

bool smaller_buchi(const BuchiResult& a, const BuchiResult& b) { return fewer_states(a.ba, b.ba); }

bool smaller_gba(const Generalized& a, const Generalized& b) {
  return std::pair(a.gba.out.size(), a.gba.num_edges()) <
         std::pair(b.gba.out.size(), b.gba.num_edges());
}

Buchi to_buchi(const BaGraph& ba, const Prepared& p, Formula f) {
  Buchi b(p.propositions);
  b.name = logic::to_string(f);
  if (ba.num_states() == 0) {
    // The empty language: one initial state without edges, as a never claim needs one.
    b.add_initial(b.add_state(false));
    return b;
  }
  for (std::size_t s = 0; s < ba.num_states(); ++s) b.add_state(ba.accepting[s]);
  for (std::size_t s = 0; s < ba.num_states(); ++s) {
    for (const BaEdge& e : ba.out[s]) {
      b.add_edge(StateId(static_cast<std::uint32_t>(s)), StateId(e.to), e.guard);
    }
  }
  for (std::uint32_t s : ba.initial) b.add_initial(StateId(s));
  return b;
}

}  // namespace

Buchi translate(Formula f, const TranslateOptions& options, TranslationStats* stats) {
  const Prepared p = prepare(f, options);
  auto build = [&](const TranslateOptions& o, bool choice_states) {
    BuchiResult r;
    const Generalized g = generalized(p, o, choice_states);
    record(&r.stats, g);
    r.explored = g.explored;
    r.ba = buchi_of(g.gba, p, o, &r.stats);
    return r;
  };
  BuchiResult best = best_of_both_forms<BuchiResult>(p, options, build, smaller_buchi);
  if (stats != nullptr) *stats = best.stats;
  return to_buchi(best.ba, p, f);
}

Tgba translate_to_tgba(Formula f, const TranslateOptions& options) {
  const Prepared p = prepare(f, options);
  auto build = [&](const TranslateOptions& o, bool choice_states) {
    return generalized(p, o, choice_states);
  };
  const Gba gba = best_of_both_forms<Generalized>(p, options, build, smaller_gba).gba;
  Tgba t(p.propositions, gba.num_sets);
  t.name = logic::to_string(f);
  if (gba.out.empty()) {
    t.add_initial(t.add_state());  // the empty language, as in translate
    return t;
  }
  for (std::size_t s = 0; s < gba.out.size(); ++s) t.add_state();
  for (std::size_t s = 0; s < gba.out.size(); ++s) {
    for (const GbaEdge& e : gba.out[s]) {
      t.add_edge(StateId(static_cast<std::uint32_t>(s)), StateId(e.to), e.guard, e.marks);
    }
  }
  for (std::uint32_t s : gba.initial) t.add_initial(StateId(s));
  return t;
}

}  // namespace tlmp::automata
