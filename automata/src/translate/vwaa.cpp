// Stage 1 of the translation: the very weak alternating automaton (Gastin & Oddoux, CAV 2001,
// Sec. 3), with F, G, W and M as states of their own instead of rewriting them into U and R.

#include <algorithm>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <utility>

#include "tlmp/logic/rewrite.hpp"
#include "vwaa.hpp"

namespace tlmp::automata::translate_detail {

namespace {

using logic::Formula;
using logic::Op;

using Bits = std::vector<std::uint64_t>;

/// A transition while δ is being built: the successor set as its own vector.
struct Draft {
  Cube guard;
  Bits successors;
  /// Accepting for the state whose δ this is (only G F f states set it by hand; for U, F and M
  /// it follows from the successors at the end).
  bool good = false;
};
using DraftList = std::vector<Draft>;

bool subset(const Bits& a, const Bits& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if ((a[i] & ~b[i]) != 0) return false;
  }
  return true;
}

bool contains(const Bits& set, std::uint32_t q) { return (set[q / 64] >> (q % 64) & 1) != 0; }

bool is_state_formula(Formula f) {
  switch (f.op()) {
    case Op::Ap:
    case Op::Not:
    case Op::Next:
    case Op::Finally:
    case Op::Globally:
    case Op::Until:
    case Op::Release:
    case Op::WeakUntil:
    case Op::StrongRelease:
      return true;
    default:
      return false;
  }
}

/// G F f as one state that loops on every letter and is accepting when it starts f (as in
/// LTL3BA's transition-based VWAA, Babiak et al., TACAS 2012): GO's two states G F f and F f
/// give a GBA state {G F f, F f} for every subset of pending F's in G(F a & F b & …).
bool is_recurrence(Formula f) { return f.is(Op::Globally) && f.child(0).is(Op::Finally); }

/// The eventualities: a run must not stay in them forever (GO Sec. 3, the final states),
/// plus the G F f states, which must start f infinitely often.
bool is_eventuality(Formula f) {
  return f.is(Op::Finally) || f.is(Op::Until) || f.is(Op::StrongRelease) || is_recurrence(f);
}

/// A boolean combination whose DNF has several terms: with choice states, under X it becomes
/// one state whose δ is its unfolding (X(f | g) moves to {f | g}, not to {f} or {g}), so that
/// the choice is made by the next letter instead of now, blindly.
bool is_choice(Formula f) {
  if (f.is(Op::Or)) return true;
  if (!f.is(Op::And)) return false;
  return std::any_of(f.children().begin(), f.children().end(),
                     [](Formula c) { return is_choice(c); });
}

class VwaaBuilder {
 public:
  VwaaBuilder(const PropositionBits& bits, const Guards& guards, const TranslateOptions& options,
              bool choice_states)
      : bits_(bits),
        guards_(guards),
        options_(options),
        edge_limit_(edge_limit(options)),
        choice_states_(choice_states) {}

  Vwaa build(Formula nnf) {
    number_states(nnf);
    words_ = words_for(formulas_.size());
    delta_memo_.resize(formulas_.size());
    DraftList initial = without_implied_states(atoms(nnf));
    std::vector<std::uint32_t> reachable = reachable_states(initial);
    merge_equal_states(initial, reachable);
    return assemble(initial, reachable);
  }

 private:
  void number_states(Formula f) {
    if (ids_.contains(f) || seen_.contains(f)) return;
    for (Formula c : f.children()) number_states(c);
    if (choice_states_ && f.is(Op::Next) && is_choice(f.child(0))) add_state(f.child(0));
    if (is_state_formula(f)) {
      ids_.emplace(f, static_cast<std::uint32_t>(formulas_.size()));
      formulas_.push_back(f);
    } else {
      seen_.emplace(f, 0);
    }
  }

  /// The initial configurations with every state dropped that another state of the same
  /// configuration implies (G p & F p is G p), then those made redundant by another removed.
  /// A configuration accepts the words of the conjunction of its states (GO Sec. 3, Lemma 2),
  /// so this keeps the language; it keeps the GBA from starting in the many configurations of
  /// (F p1 | G p2) & (F p2 | G p3) & … whose language another one contains. Only at the start:
  /// inside the automaton, dropping an eventuality would change which edges carry its mark.
  DraftList without_implied_states(const DraftList& initial) {
    std::vector<std::uint32_t> states;
    for (const Draft& d : initial) {
      for (std::uint32_t q = 0; q < formulas_.size(); ++q) {
        if (contains(d.successors, q) && std::find(states.begin(), states.end(), q) == states.end())
          states.push_back(q);
      }
    }
    if (states.size() > kMaxImplicationStates) return initial;
    std::map<std::pair<std::uint32_t, std::uint32_t>, bool> memo;
    auto implies = [&](std::uint32_t p, std::uint32_t q) {
      auto [it, fresh] = memo.try_emplace({p, q}, false);
      if (fresh) it->second = logic::implies(formulas_[p], formulas_[q]);
      return it->second;
    };
    DraftList out;
    for (Draft d : initial) {
      for (std::uint32_t q : states) {
        if (!contains(d.successors, q)) continue;
        for (std::uint32_t p : states) {
          if (p != q && contains(d.successors, p) && implies(p, q)) {
            d.successors[q / 64] &= ~(std::uint64_t{1} << (q % 64));
            break;
          }
        }
      }
      insert(out, std::move(d), false);
    }
    // C's language is contained in C''s when every state of C' is implied by one of C: of two
    // such configurations (with C's guard implying C''s) only C' is needed.
    auto contained = [&](const Draft& c, const Draft& wider) {
      if (!guards_.implies(c.guard, wider.guard)) return false;
      for (std::uint32_t q : states) {
        if (!contains(wider.successors, q)) continue;
        const bool implied = std::any_of(states.begin(), states.end(), [&](std::uint32_t p) {
          return contains(c.successors, p) && implies(p, q);
        });
        if (!implied) return false;
      }
      return true;
    };
    std::vector<bool> dropped(out.size(), false);
    for (std::size_t i = 0; i < out.size(); ++i) {
      for (std::size_t j = 0; j < out.size() && !dropped[i]; ++j) {
        if (j != i && !dropped[j] && contained(out[i], out[j])) dropped[i] = true;
      }
    }
    DraftList kept;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!dropped[i]) kept.push_back(std::move(out[i]));
    }
    return kept;
  }

  /// Beyond this many distinct states in the initial configurations the pairwise implication
  /// checks are skipped (they are quadratic; the benchmark formulas have a few dozen).
  static constexpr std::size_t kMaxImplicationStates = 128;

  void add_state(Formula f) {
    if (ids_.contains(f)) return;
    seen_.erase(f);
    ids_.emplace(f, static_cast<std::uint32_t>(formulas_.size()));
    formulas_.push_back(f);
  }

  Bits empty_set() const { return Bits(words_, 0); }
  Bits singleton(std::uint32_t q) const {
    Bits b = empty_set();
    b[q / 64] |= std::uint64_t{1} << (q % 64);
    return b;
  }

  /// Adds `d` unless a transition of `list` makes it redundant, and removes those it makes
  /// redundant (GO Sec. 3: (α1, e1) makes (α2, e2) redundant when α2 ⇒ α1 and e1 ⊆ e2; with
  /// `use_good`, the redundant one must not be accepting unless the other is).
  void insert(DraftList& list, Draft d, bool use_good) const {
    auto covers = [&](const Draft& a, const Draft& b) {
      return guards_.implies(b.guard, a.guard) && subset(a.successors, b.successors) &&
             (!use_good || a.good || !b.good);
    };
    for (const Draft& t : list) {
      if (covers(t, d)) return;
    }
    std::erase_if(list, [&](const Draft& t) { return covers(d, t); });
    list.push_back(std::move(d));
    check_limit("alternating automaton", "transitions from one state", list.size(), edge_limit_,
                options_);
  }

  /// δ(f) ⊗ δ(g) (GO Sec. 3): pairwise conjunctions, contradictory guards dropped.
  DraftList product(const DraftList& a, const DraftList& b) const {
    DraftList out;
    for (const Draft& x : a) {
      for (const Draft& y : b) {
        const Cube guard = guards_.conj(x.guard, y.guard);
        if (!guard.satisfiable()) continue;
        Draft d{guard, x.successors, false};
        for (std::size_t i = 0; i < words_; ++i) d.successors[i] |= y.successors[i];
        insert(out, std::move(d), false);
      }
    }
    return out;
  }

  DraftList unite(const DraftList& a, const DraftList& b) const {
    DraftList out = a;
    for (const Draft& y : b) insert(out, y, false);
    return out;
  }

  DraftList self_loop(std::uint32_t q) const { return {Draft{Cube::top(), singleton(q), false}}; }

  Cube literal(Formula f) const {
    if (f.is(Op::Ap)) return Guards::literal(bits_.at(f), true);
    return Guards::literal(bits_.at(f.child(0)), false);
  }

  /// The DNF of `f` over states (GO's f̄): the initial configurations, and the successors of X.
  const DraftList& atoms(Formula f) {
    if (auto it = atoms_memo_.find(f); it != atoms_memo_.end()) return it->second;
    DraftList out;
    switch (f.op()) {
      case Op::True:
        out.push_back(Draft{Cube::top(), empty_set(), false});
        break;
      case Op::False:
        break;
      case Op::And: {
        out = atoms(f.child(0));
        for (std::size_t i = 1; i < f.num_children(); ++i) out = product(out, atoms(f.child(i)));
        break;
      }
      case Op::Or:
        for (Formula c : f.children()) {
          for (const Draft& d : atoms(c)) insert(out, d, false);
        }
        break;
      default:
        out.push_back(Draft{Cube::top(), singleton(ids_.at(f)), false});
    }
    return atoms_memo_.emplace(f, std::move(out)).first->second;
  }

  /// The one-step unfolding of a boolean combination of states: δ extended to & and | (GO
  /// Sec. 3: δ(f & g) = δ(f) ⊗ δ(g), δ(f | g) = δ(f) ∪ δ(g)), without acceptance.
  const DraftList& unfold(Formula f) {
    if (auto it = unfold_memo_.find(f); it != unfold_memo_.end()) return it->second;
    DraftList out;
    switch (f.op()) {
      case Op::True:
        out.push_back(Draft{Cube::top(), empty_set(), false});
        break;
      case Op::False:
        break;
      case Op::And: {
        out = unfold(f.child(0));
        for (std::size_t i = 1; i < f.num_children(); ++i) out = product(out, unfold(f.child(i)));
        break;
      }
      case Op::Or:
        for (Formula c : f.children()) {
          for (const Draft& d : unfold(c)) insert(out, d, false);
        }
        break;
      default:
        // Another state's δ, where only its own acceptance mattered: without it, more of its
        // transitions may be redundant (G F a: (a, {GFa}) under (true, {GFa})).
        for (Draft d : delta(ids_.at(f))) {
          d.good = false;
          insert(out, std::move(d), false);
        }
    }
    return unfold_memo_.emplace(f, std::move(out)).first->second;
  }

  /// δ(q) for a state (GO Sec. 3, with F g = true U g, G g = false R g, f W g = (f U g) | G f
  /// and f M g = (f R g) & F f unfolded directly).
  const DraftList& delta(std::uint32_t q) {
    if (delta_memo_[q]) return *delta_memo_[q];
    const Formula f = formulas_[q];
    DraftList out;
    switch (f.op()) {
      case Op::Ap:
      case Op::Not:
        out.push_back(Draft{literal(f), empty_set(), false});
        break;
      case Op::Next:
        if (choice_states_ && is_choice(f.child(0))) {
          out.push_back(Draft{Cube::top(), singleton(ids_.at(f.child(0))), false});
        } else {
          out = atoms(f.child(0));
        }
        break;
      case Op::And:
      case Op::Or:
        out = unfold(f);
        break;
      case Op::Finally:  // δ(g) ∪ {(⊤, {F g})}
        out = unite(unfold(f.child(0)), self_loop(q));
        break;
      case Op::Globally:
        if (is_recurrence(f)) {
          // δ(G F g) = {(α, e ∪ {GFg}) accepting : (α, e) ∈ δ(g)} ∪ {(⊤, {GFg}) not accepting}
          for (Draft d : unfold(f.child(0).child(0))) {
            d.successors[q / 64] |= std::uint64_t{1} << (q % 64);
            d.good = true;
            insert(out, std::move(d), true);
          }
          insert(out, Draft{Cube::top(), singleton(q), false}, true);
        } else {  // δ(g) ⊗ {(⊤, {G g})}
          out = product(unfold(f.child(0)), self_loop(q));
        }
        break;
      case Op::Until:      // δ(g) ∪ (δ(f) ⊗ {(⊤, {f U g})})
      case Op::WeakUntil:  // the same; W is not an eventuality
        out = unite(unfold(f.child(1)), product(unfold(f.child(0)), self_loop(q)));
        break;
      case Op::Release:        // δ(g) ⊗ (δ(f) ∪ {(⊤, {f R g})})
      case Op::StrongRelease:  // the same; M is an eventuality
        out = product(unfold(f.child(1)), unite(unfold(f.child(0)), self_loop(q)));
        break;
      default:
        break;
    }
    if (is_eventuality(f) && !is_recurrence(f)) {
      // T_u (GO Sec. 4): the transitions of an until state that leave it.
      for (Draft& d : out) d.good = !contains(d.successors, q);
    }
    delta_memo_[q] = std::move(out);
    return *delta_memo_[q];
  }

  std::vector<std::uint32_t> reachable_states(const DraftList& initial) {
    std::vector<bool> seen(formulas_.size(), false);
    std::vector<std::uint32_t> order;
    std::deque<std::uint32_t> queue;
    auto visit = [&](const Bits& set) {
      for (std::uint32_t q = 0; q < formulas_.size(); ++q) {
        if (contains(set, q) && !seen[q]) {
          seen[q] = true;
          order.push_back(q);
          queue.push_back(q);
        }
      }
    };
    for (const Draft& d : initial) visit(d.successors);
    while (!queue.empty()) {
      const std::uint32_t q = queue.front();
      queue.pop_front();
      for (const Draft& d : delta(q)) visit(d.successors);
      check_limit("alternating automaton", "states", order.size(), options_.max_states, options_);
    }
    return order;
  }

  /// GO Sec. 3: states with the same transitions (a loop to itself counting as the same) and of
  /// the same kind are one state; merging some can make others equal, so to a fixpoint.
  void merge_equal_states(DraftList& initial, std::vector<std::uint32_t>& reachable) {
    std::vector<std::uint32_t> representative(formulas_.size());
    for (std::uint32_t q = 0; q < formulas_.size(); ++q) representative[q] = q;
    for (bool merged = true; merged;) {
      merged = false;
      std::map<std::vector<std::uint64_t>, std::uint32_t> by_key;
      for (std::uint32_t q : reachable) {
        if (representative[q] != q) continue;
        const auto [it, fresh] = by_key.emplace(state_key(q), q);
        if (!fresh) {
          representative[q] = it->second;
          merged = true;
        }
      }
      if (!merged) break;
      auto rename = [&](DraftList& list) {
        DraftList renamed;
        for (Draft d : list) {
          Bits set = empty_set();
          for (std::uint32_t r = 0; r < formulas_.size(); ++r) {
            if (contains(d.successors, r))
              set[representative[r] / 64] |= std::uint64_t{1} << (representative[r] % 64);
          }
          d.successors = std::move(set);
          insert(renamed, std::move(d), true);
        }
        list = std::move(renamed);
      };
      std::erase_if(reachable, [&](std::uint32_t q) { return representative[q] != q; });
      for (std::uint32_t q : reachable) rename(*delta_memo_[q]);
      rename(initial);
    }
  }

  /// What identifies a state's behaviour: its kind and its transitions, sorted, with its own
  /// bit as a separate flag.
  std::vector<std::uint64_t> state_key(std::uint32_t q) {
    const Formula f = formulas_[q];
    std::vector<std::vector<std::uint64_t>> transitions;
    for (const Draft& d : delta(q)) {
      std::vector<std::uint64_t> t{d.guard.pos, d.guard.neg, d.good ? 1u : 0u,
                                   contains(d.successors, q) ? 1u : 0u};
      for (std::size_t w = 0; w < words_; ++w) {
        t.push_back(w == q / 64 ? d.successors[w] & ~(std::uint64_t{1} << (q % 64))
                                : d.successors[w]);
      }
      transitions.push_back(std::move(t));
    }
    std::sort(transitions.begin(), transitions.end());
    std::vector<std::uint64_t> key{is_recurrence(f) ? 2u : is_eventuality(f) ? 1u : 0u};
    for (const auto& t : transitions) key.insert(key.end(), t.begin(), t.end());
    return key;
  }

  /// The reachable states renumbered with the eventualities first, so that state i < num_sets
  /// owns acceptance bit i and the eventualities of a set are its first word's low bits.
  Vwaa assemble(const DraftList& initial, std::vector<std::uint32_t> reachable) {
    std::stable_partition(reachable.begin(), reachable.end(),
                          [&](std::uint32_t q) { return is_eventuality(formulas_[q]); });
    Vwaa a;
    a.words = words_for(reachable.size());
    std::vector<std::uint32_t> renumber(formulas_.size(), 0);
    for (std::uint32_t i = 0; i < reachable.size(); ++i) renumber[reachable[i]] = i;
    auto remap = [&](const Bits& set) {
      Bits out(a.words, 0);
      for (std::uint32_t q = 0; q < formulas_.size(); ++q) {
        if (contains(set, q)) out[renumber[q] / 64] |= std::uint64_t{1} << (renumber[q] % 64);
      }
      return out;
    };
    for (std::uint32_t old : reachable) {
      VwaaState s;
      s.formula = formulas_[old];
      if (is_eventuality(s.formula)) {
        if (a.num_sets == 64) {
          throw TranslationLimit(
              "LTL translation stopped: the formula has more than 64 eventualities (until, "
              "F, M and G F subformulas), the most acceptance sets a generalized Büchi "
              "automaton here can have");
        }
        s.acceptance = std::uint64_t{1} << a.num_sets++;
      }
      for (const Draft& d : delta(old)) {
        const Bits set = remap(d.successors);
        s.transitions.push_back(VwaaTransition{d.guard, d.good ? s.acceptance : 0, a.pool.size()});
        a.pool.insert(a.pool.end(), set.begin(), set.end());
      }
      a.states.push_back(std::move(s));
    }
    for (const Draft& d : initial) a.initial.push_back(remap(d.successors));
    a.one_shot = one_shot_eventualities(a);
    return a;
  }

  /// Vwaa::one_shot: an until state (not G F f, whose accepting transitions loop) none of
  /// whose ancestors in the successor relation has a self-loop.
  static std::uint64_t one_shot_eventualities(const Vwaa& a) {
    const std::size_t n = a.states.size();
    auto in = [&](const std::uint64_t* set, std::size_t q) {
      return (set[q / 64] >> (q % 64) & 1) != 0;
    };
    std::vector<bool> loops(n, false);
    std::vector<std::vector<std::uint32_t>> parents(n);
    for (std::size_t q = 0; q < n; ++q) {
      for (const VwaaTransition& t : a.states[q].transitions) {
        const std::uint64_t* set = a.successors(t);
        for (std::size_t r = 0; r < n; ++r) {
          if (!in(set, r)) continue;
          if (r == q) {
            loops[q] = true;
          } else {
            parents[r].push_back(static_cast<std::uint32_t>(q));
          }
        }
      }
    }
    std::uint64_t result = 0;
    for (std::size_t u = 0; u < a.num_sets; ++u) {
      if (is_recurrence(a.states[u].formula)) continue;
      std::vector<bool> seen(n, false);
      std::vector<std::uint32_t> stack(parents[u].begin(), parents[u].end());
      bool regenerable = false;
      while (!stack.empty() && !regenerable) {
        const std::uint32_t q = stack.back();
        stack.pop_back();
        if (q == u || seen[q]) continue;
        seen[q] = true;
        regenerable = loops[q];
        stack.insert(stack.end(), parents[q].begin(), parents[q].end());
      }
      if (!regenerable) result |= std::uint64_t{1} << u;
    }
    return result;
  }

  const PropositionBits& bits_;
  const Guards& guards_;
  const TranslateOptions& options_;
  const std::size_t edge_limit_;
  const bool choice_states_;
  std::size_t words_ = 1;
  std::unordered_map<Formula, std::uint32_t> ids_;
  std::unordered_map<Formula, char> seen_;
  std::vector<Formula> formulas_;
  std::unordered_map<Formula, DraftList> atoms_memo_;
  std::unordered_map<Formula, DraftList> unfold_memo_;
  std::vector<std::optional<DraftList>> delta_memo_;
};

}  // namespace

bool has_choice_under_next(Formula nnf) {
  std::unordered_map<Formula, bool> memo;
  std::function<bool(Formula)> visit = [&](Formula f) {
    if (auto it = memo.find(f); it != memo.end()) return it->second;
    bool found = f.is(Op::Next) && is_choice(f.child(0));
    for (Formula c : f.children()) found = found || visit(c);
    memo.emplace(f, found);
    return found;
  };
  return visit(nnf);
}

Vwaa build_vwaa(Formula nnf, const PropositionBits& bits, const Guards& guards,
                const TranslateOptions& options, bool choice_states) {
  return VwaaBuilder(bits, guards, options, choice_states).build(nnf);
}

}  // namespace tlmp::automata::translate_detail
