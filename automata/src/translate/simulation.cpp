// The last reduction of the translation: direct simulation on the Büchi automaton (Dill, Hu &
// Wong-Toi 1991; as used for LTL translation by Etessami & Holzmann, CONCUR 2000, and Somenzi &
// Bloem, CAV 2000). t directly simulates s when t is accepting if s is, and every move of s on a
// letter can be answered by a move of t on the same letter to a state simulating s's target.
// Mutually simulating states are merged, and an edge is dropped when another edge of its
// state, with a weaker or equal guard, leads to a state strictly simulating its target (a
// "little brother", Bustan & Grumberg 2003): both preserve the language.

#include <algorithm>
#include <bit>

#include "buchi_graph.hpp"

namespace tlmp::automata::translate_detail {

namespace {

/// Bound on the work of one simulation computation (pairs of edges compared). Beyond it the
/// automaton is left as it is: the reduction is an optimisation, and the quadratic relation on
/// an automaton such as and-F n = 12 (4,096 states, 531,441 edges) would cost more than the
/// rest of the translation.
constexpr std::size_t kWorkBudget = 150'000'000;
/// The relation is an n × n bit matrix (3 MB here); beyond this size the first round alone
/// exceeds the work budget on the benchmark families.
constexpr std::size_t kMaxStates = 5'000;
/// Bound on the case splits of one guard-coverage check.
constexpr int kSplitBudget = 256;

/// A square bit matrix: row s holds the states that simulate s.
class Relation {
 public:
  explicit Relation(std::size_t n) : n_(n), words_(words_for(n)), bits_(n * words_, 0) {}
  bool test(std::size_t s, std::size_t t) const {
    return (bits_[s * words_ + t / 64] >> (t % 64) & 1) != 0;
  }
  void set(std::size_t s, std::size_t t) {
    bits_[s * words_ + t / 64] |= std::uint64_t{1} << (t % 64);
  }
  void reset(std::size_t s, std::size_t t) {
    bits_[s * words_ + t / 64] &= ~(std::uint64_t{1} << (t % 64));
  }
  std::size_t size() const { return n_; }

 private:
  std::size_t n_;
  std::size_t words_;
  std::vector<std::uint64_t> bits_;
};

class DirectSimulation {
 public:
  DirectSimulation(const BaGraph& ba, const Guards& guards)
      : ba_(ba), guards_(guards), rel_(ba.num_states()) {}

  /// The greatest direct simulation, by refinement from "acceptance is respected": rounds over
  /// the remaining pairs, each using the relation as already refined in the round, until one
  /// removes nothing. False when the work budget ran out (the relation is then not usable).
  bool compute() {
    const std::size_t n = ba_.num_states();
    for (std::size_t s = 0; s < n; ++s) {
      for (std::size_t t = 0; t < n; ++t) {
        if (!ba_.accepting[s] || ba_.accepting[t]) rel_.set(s, t);
      }
    }
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t s = 0; s < n; ++s) {
        for (std::size_t t = 0; t < n; ++t) {
          if (s == t || !rel_.test(s, t)) continue;
          if (!answers(s, t)) {
            rel_.reset(s, t);
            changed = true;
          }
          if (work_ > kWorkBudget) return false;
        }
      }
    }
    return true;
  }

  /// t simulates s.
  bool simulates(std::size_t s, std::size_t t) const { return rel_.test(s, t); }

 private:
  /// Every move of s is answered by t under the current relation.
  bool answers(std::size_t s, std::size_t t) {
    for (const BaEdge& e : ba_.out[s]) {
      candidates_.clear();
      for (const BaEdge& f : ba_.out[t]) {
        if (!rel_.test(e.to, f.to)) continue;
        if (guards_.implies(e.guard, f.guard)) {
          candidates_.clear();
          candidates_.push_back(Cube::top());
          break;
        }
        if (guards_.conj(e.guard, f.guard).satisfiable()) candidates_.push_back(f.guard);
      }
      work_ += ba_.out[t].size();
      int splits = kSplitBudget;
      if (!covered(e.guard, candidates_, splits)) return false;
    }
    return true;
  }

  /// Every letter of `a` satisfies one of `cubes`, by Shannon expansion on a literal of a
  /// candidate. Gives up (false, which only makes the relation smaller) after `splits` splits.
  bool covered(Cube a, const std::vector<Cube>& cubes, int& splits) const {
    std::uint64_t pick = 0;
    for (Cube c : cubes) {
      if (!guards_.conj(a, c).satisfiable()) continue;
      if (guards_.implies(a, c)) return true;
      if (pick == 0) {
        // A literal of c that a does not decide (it exists, as a ∧ c is satisfiable and a does
        // not imply c).
        std::uint64_t open = (c.pos & ~a.pos) | (c.neg & ~a.neg);
        for (std::uint64_t p = open; p != 0; p &= p - 1) {
          const std::uint64_t bit = p & (~p + 1);
          if (!guards_.implies(a, Cube{(c.pos & bit), (c.neg & bit)})) {
            pick = bit;
            break;
          }
        }
      }
    }
    if (pick == 0 || --splits < 0) return false;
    const Cube with = guards_.conj(a, Cube{pick, 0});
    const Cube without = guards_.conj(a, Cube{0, pick});
    return (!with.satisfiable() || covered(with, cubes, splits)) &&
           (!without.satisfiable() || covered(without, cubes, splits));
  }

  const BaGraph& ba_;
  const Guards& guards_;
  Relation rel_;
  std::vector<Cube> candidates_;
  std::size_t work_ = 0;
};

}  // namespace

bool reduce_by_simulation(BaGraph& ba, const Guards& guards) {
  const std::size_t n = ba.num_states();
  // Every pair is checked at least once, and each check looks at the simulating state's
  // edges: skip before allocating the n × n relation when that alone is over budget.
  if (n < 2 || n > kMaxStates || n * n > kWorkBudget || n * ba.num_edges() > 4 * kWorkBudget)
    return false;
  DirectSimulation sim(ba, guards);
  if (!sim.compute()) return false;

  constexpr std::uint32_t kUnassigned = ~std::uint32_t{0};
  std::vector<std::uint32_t> cls(n, kUnassigned);
  std::vector<std::uint32_t> rep;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (cls[s] != kUnassigned) continue;
    cls[s] = static_cast<std::uint32_t>(rep.size());
    for (std::uint32_t t = s + 1; t < n; ++t) {
      if (cls[t] == kUnassigned && sim.simulates(s, t) && sim.simulates(t, s)) cls[t] = cls[s];
    }
    rep.push_back(s);
  }
  const std::size_t k = rep.size();
  auto strictly_below = [&](std::uint32_t c, std::uint32_t d) {
    return sim.simulates(rep[c], rep[d]) && !sim.simulates(rep[d], rep[c]);
  };

  bool changed = k < n;
  BaGraph out;
  out.out.resize(k);
  out.accepting.assign(k, false);
  for (std::uint32_t s = 0; s < n; ++s) {
    out.accepting[cls[s]] = ba.accepting[s];
    for (BaEdge e : ba.out[s]) {
      e.to = cls[e.to];
      if (std::find(out.out[cls[s]].begin(), out.out[cls[s]].end(), e) == out.out[cls[s]].end()) {
        out.out[cls[s]].push_back(e);
      }
    }
  }
  for (auto& edges : out.out) {
    std::vector<BaEdge> kept;
    for (const BaEdge& e : edges) {
      const bool little = std::any_of(edges.begin(), edges.end(), [&](const BaEdge& f) {
        return strictly_below(e.to, f.to) && guards.implies(e.guard, f.guard);
      });
      if (!little) kept.push_back(e);
    }
    changed = changed || kept.size() != edges.size();
    edges = std::move(kept);
  }
  for (std::uint32_t s : ba.initial) {
    if (std::find(out.initial.begin(), out.initial.end(), cls[s]) == out.initial.end()) {
      out.initial.push_back(cls[s]);
    }
  }
  // An initial state strictly simulated by another initial state adds no run.
  const std::size_t initial_count = out.initial.size();
  std::vector<std::uint32_t> initial;
  for (std::uint32_t c : out.initial) {
    const bool dominated = std::any_of(out.initial.begin(), out.initial.end(),
                                       [&](std::uint32_t d) { return strictly_below(c, d); });
    if (!dominated) initial.push_back(c);
  }
  changed = changed || initial.size() != initial_count;
  out.initial = std::move(initial);
  ba = std::move(out);
  return changed;
}

}  // namespace tlmp::automata::translate_detail
