#include "tlmp/logic/rewrite.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

// The rules and their justifications are listed in docs/rewriting.md. Throughout, "f ⇒ g"
// means that G(f -> g) is valid: f implies g at every position of every word, which is what a
// rewrite below a temporal operator needs.

namespace tlmp::logic {

namespace {

// ---------------------------------------------------------------------------------------------
// Negation normal form
// ---------------------------------------------------------------------------------------------

/// Computes the NNF of both polarities of every node it meets, once per node: a formula is a
/// DAG, and `f <-> g` uses f and g twice in each polarity, so nested `<->` would otherwise take
/// exponential time.
class NnfBuilder {
 public:
  Formula positive(Formula f) {
    if (auto it = positive_memo_.find(f); it != positive_memo_.end()) return it->second;
    Formula result = build_positive(f);
    positive_memo_.emplace(f, result);
    return result;
  }

  Formula negative(Formula f) {
    if (auto it = negative_memo_.find(f); it != negative_memo_.end()) return it->second;
    Formula result = build_negative(f);
    negative_memo_.emplace(f, result);
    return result;
  }

 private:
  std::vector<Formula> positive_all(std::span<const Formula> fs) {
    std::vector<Formula> out;
    out.reserve(fs.size());
    for (Formula f : fs) out.push_back(positive(f));
    return out;
  }

  std::vector<Formula> negative_all(std::span<const Formula> fs) {
    std::vector<Formula> out;
    out.reserve(fs.size());
    for (Formula f : fs) out.push_back(negative(f));
    return out;
  }

  Formula build_positive(Formula f) {
    switch (f.op()) {
      case Op::True: case Op::False: case Op::Ap:
        return f;
      case Op::Not:
        return negative(f.child(0));
      case Op::Implies:  // f -> g = !f | g
        return Formula::Or({negative(f.child(0)), positive(f.child(1))});
      case Op::Equiv: {  // f <-> g = (f & g) | (!f & !g)
        Formula a = f.child(0), b = f.child(1);
        return Formula::Or({Formula::And({positive(a), positive(b)}),
                            Formula::And({negative(a), negative(b)})});
      }
      default:  // X F G & | U R W M keep their operator.
        return Formula::make(f.op(), positive_all(f.children()));
    }
  }

  // The dualities of LTL: !X f = X !f, !F f = G !f, !(f U g) = !f R !g, !(f W g) = !f M !g
  // (f W g = (f U g) | G f and f M g = (f R g) & F f), and De Morgan for & and |.
  Formula build_negative(Formula f) {
    auto neg = [&](std::size_t i) { return negative(f.child(i)); };
    switch (f.op()) {
      case Op::True: return Formula::ff();
      case Op::False: return Formula::tt();
      case Op::Ap: return Formula::Not(f);
      case Op::Not: return positive(f.child(0));
      case Op::Next: return Formula::X(neg(0));
      case Op::Finally: return Formula::G(neg(0));
      case Op::Globally: return Formula::F(neg(0));
      case Op::And: return Formula::Or(negative_all(f.children()));
      case Op::Or: return Formula::And(negative_all(f.children()));
      case Op::Implies:  // !(f -> g) = f & !g
        return Formula::And({positive(f.child(0)), neg(1)});
      case Op::Equiv: {  // !(f <-> g) = (f & !g) | (!f & g)
        Formula a = f.child(0), b = f.child(1);
        return Formula::Or({Formula::And({positive(a), negative(b)}),
                            Formula::And({negative(a), positive(b)})});
      }
      case Op::Until: return Formula::R(neg(0), neg(1));
      case Op::Release: return Formula::U(neg(0), neg(1));
      case Op::WeakUntil: return Formula::M(neg(0), neg(1));
      case Op::StrongRelease: return Formula::W(neg(0), neg(1));
    }
    return Formula::Not(f);  // unreachable: every operator is handled above
  }

  std::unordered_map<Formula, Formula> positive_memo_;
  std::unordered_map<Formula, Formula> negative_memo_;
};

// ---------------------------------------------------------------------------------------------
// Simplification
// ---------------------------------------------------------------------------------------------

/// Every rule strictly decreases (tree size, number of temporal operators, number of pairs of an
/// X below an F or G) lexicographically, so the rounds reach a fixpoint; the bound only guards
/// against a mistake in that argument. The idempotence property test checks it is never hit.
constexpr int kMaxRounds = 64;

struct PairHash {
  std::size_t operator()(const std::pair<std::uint64_t, std::uint64_t>& p) const {
    return std::hash<std::uint64_t>{}(p.first * 0x9e3779b97f4a7c15ULL ^ p.second);
  }
};

/// One simplification run: memo tables shared by all rounds (each table caches a function of
/// the formula alone, so reuse across rounds is sound).
class Simplifier {
 public:
  Formula run(Formula f) {
    for (int round = 0; round < kMaxRounds; ++round) {
      Formula next = simplify_tree(f);
      if (next == f) break;
      f = next;
    }
    return f;
  }

  Formula nnf(Formula f) { return nnf_.positive(f); }

  /// A sound, incomplete check that f ⇒ g (at every position of every word), memoised.
  bool implies(Formula f, Formula g) {
    if (f == g || g.is_tt() || f.is_ff()) return true;
    if (f.is_tt() || g.is_ff()) return false;  // would need validity / unsatisfiability
    auto key = std::make_pair(f.id(), g.id());
    if (auto it = implies_memo_.find(key); it != implies_memo_.end()) return it->second;
    bool result = implies_uncached(f, g);
    implies_memo_.emplace(key, result);
    return result;
  }

 private:
  // ---- one bottom-up pass ----

  Formula simplify_tree(Formula f) {
    if (auto it = pass_memo_.find(f); it != pass_memo_.end()) return it->second;
    std::vector<Formula> children;
    children.reserve(f.num_children());
    for (Formula c : f.children()) children.push_back(simplify_tree(c));
    Formula result = simplify_node(f.op(), std::move(children), f);
    pass_memo_.emplace(f, result);
    return result;
  }

  /// `op` applied to already simplified operands; `original` is returned for leaves.
  Formula simplify_node(Op op, std::vector<Formula> c, Formula original) {
    switch (op) {
      case Op::True: case Op::False: case Op::Ap: return original;
      case Op::Next: return simplify_next(c[0]);
      case Op::Finally: return simplify_finally(c[0]);
      case Op::Globally: return simplify_globally(c[0]);
      case Op::And: return simplify_and(std::move(c));
      case Op::Or: return simplify_or(std::move(c));
      case Op::Until: return simplify_until(c[0], c[1]);
      case Op::Release: return simplify_release(c[0], c[1]);
      case Op::WeakUntil: return simplify_weak_until(c[0], c[1]);
      case Op::StrongRelease: return simplify_strong_release(c[0], c[1]);
      default:  // !, ->, <-> occur only with options.nnf == false: rebuilt, not rewritten.
        return Formula::make(op, std::move(c));
    }
  }

  // ---- unary temporal operators ----

  // A formula both eventual and universal is prefix independent (f = F f = G f), so X f = f.
  static Formula simplify_next(Formula f) {
    if (f.is_eventual() && f.is_universal()) return f;
    return Formula::X(f);
  }

  // X commutes with F and G (the semantics shifts by one position either way). X is moved out,
  // F X g = X F g and G X g = X G g, rather than in: F and G then sit directly over their
  // operand, where F(g U h) = F h, G(g R h) = G h, F e = e and G u = u can see it, and the X's
  // of sibling operands meet at the top, where X f & X g = X(f & g) merges them.
  Formula simplify_finally(Formula f) {
    if (f.is_eventual()) return f;                                         // F e = e
    if (has_step_pair(f, false)) return Formula::tt();                     // F(c | X d), !c ⇒ d
    if (f.is(Op::Next)) return Formula::X(Formula::F(f.child(0)));         // F X g = X F g
    if (f.is(Op::Until)) return Formula::F(f.child(1));                    // F(g U h) = F h
    if (f.is(Op::StrongRelease)) {                                         // F(g M h) = F(g & h)
      return Formula::F(Formula::And({f.child(0), f.child(1)}));
    }
    return Formula::F(f);
  }

  Formula simplify_globally(Formula f) {
    if (f.is_universal()) return f;                                        // G u = u
    if (has_step_pair(f, true)) return Formula::ff();                      // G(c & X d), d ⇒ !c
    if (f.is(Op::Next)) return Formula::X(Formula::G(f.child(0)));         // G X g = X G g
    if (f.is(Op::Release)) return Formula::G(f.child(1));                  // G(g R h) = G h
    if (f.is(Op::WeakUntil)) {                                             // G(g W h) = G(g | h)
      return Formula::G(Formula::Or({f.child(0), f.child(1)}));
    }
    return Formula::G(f);
  }

  /// F(c | X d) is valid when !c ⇒ d: if c never holds, then !c, hence d, holds at position 1.
  /// Dually G(c & X d) is unsatisfiable when d ⇒ !c (G(!p & X p)). `conjunction` picks G.
  bool has_step_pair(Formula f, bool conjunction) {
    if (!f.is(conjunction ? Op::And : Op::Or)) return false;
    for (Formula c : f.children()) {
      for (Formula x : f.children()) {
        if (!x.is(Op::Next) || x == c) continue;
        if (conjunction ? implies(x.child(0), negation(c)) : implies(negation(c), x.child(0))) return true;
      }
    }
    return false;
  }

  // ---- binary temporal operators ----

  /// X f op X g = X(f op g) for U R W M: X shifts both operands alike.
  static std::optional<Formula> pull_next(Op op, Formula f, Formula g) {
    if (f.is(Op::Next) && g.is(Op::Next)) {
      return Formula::X(Formula::make(op, {f.child(0), g.child(0)}));
    }
    return std::nullopt;
  }

  /// f U (h | G f) = f W h: where G f releases the U, f has held all along (f U G f = G f);
  /// dually f R (h & F f) = f M h. `release` picks the dual.
  static std::optional<Formula> weak_form(Formula f, Formula g, bool release) {
    const Formula closing = release ? Formula::F(f) : Formula::G(f);
    if (g == closing) return g;
    if (!g.is(release ? Op::And : Op::Or)) return std::nullopt;
    std::vector<Formula> rest;
    for (Formula c : g.children()) {
      if (c != closing) rest.push_back(c);
    }
    if (rest.size() == g.num_children()) return std::nullopt;
    return release ? Formula::M(f, Formula::And(rest)) : Formula::W(f, Formula::Or(rest));
  }

  Formula simplify_until(Formula f, Formula g) {
    if (g.is_eventual()) return g;                                  // f U e = e: f U e ⇒ F e = e
    if (implies(f, g)) return g;                                    // f U g = g
    if (implies(negation(f), g)) return Formula::F(g);              // G(f | g) makes U = F
    if (auto w = weak_form(f, g, false)) return *w;                 // f U (h | G f) = f W h
    if (g.is(Op::Until) && g.child(0) == f) return g;               // f U (f U h) = f U h
    if (f.is(Op::Until) && f.child(1) == g) return f;               // (h U g) U g = h U g
    if (auto x = pull_next(Op::Until, f, g)) return *x;
    return Formula::U(f, g);
  }

  Formula simplify_release(Formula f, Formula g) {
    if (g.is_universal()) return g;                                 // f R u = u: u = G u ⇒ f R u
    if (implies(g, f)) return g;                                    // f R g = g
    if (implies(f, negation(g))) return Formula::G(g);              // f & g never: R = G
    if (auto m = weak_form(f, g, true)) return *m;                  // f R (h & F f) = f M h
    if (g.is(Op::Release) && g.child(0) == f) return g;             // f R (f R h) = f R h
    if (f.is(Op::Release) && f.child(1) == g) return f;             // (h R g) R g = h R g
    if (auto x = pull_next(Op::Release, f, g)) return *x;
    return Formula::R(f, g);
  }

  Formula simplify_weak_until(Formula f, Formula g) {
    if (implies(f, g)) return g;                                    // f W g = g
    if (implies(negation(f), g)) return Formula::tt();              // G(f | g) holds
    if (g.is(Op::WeakUntil) && g.child(0) == f) return g;           // f W (f W h) = f W h
    if (f.is(Op::WeakUntil) && f.child(1) == g) return f;           // (h W g) W g = h W g
    if (auto x = pull_next(Op::WeakUntil, f, g)) return *x;
    return Formula::W(f, g);
  }

  Formula simplify_strong_release(Formula f, Formula g) {
    if (implies(g, f)) return g;                                    // f M g = g
    if (implies(f, negation(g))) return Formula::ff();              // f & g never
    if (g.is(Op::StrongRelease) && g.child(0) == f) return g;       // f M (f M h) = f M h
    if (f.is(Op::StrongRelease) && f.child(1) == g) return f;       // (h M g) M g = h M g
    if (auto x = pull_next(Op::StrongRelease, f, g)) return *x;
    return Formula::M(f, g);
  }

  // ---- & and | ----

  /// Which operands of an n-ary operator merge into one, and how: `key` says whether an operand
  /// takes part and with which shared part; `build` makes the merged operand from the shared part
  /// and the list of differing parts.
  struct MergeRule {
    std::optional<Formula> (*key)(Formula);
    Formula (*build)(std::optional<Formula> shared, std::vector<Formula> parts);
    Formula (*part)(Formula);
  };

  /// Merges the operands with the same key under `rule` into one operand. A group of n ≥ 2
  /// operands, each k + |part_i| nodes, becomes one of at most k + 1 + Σ|part_i| nodes (the
  /// shared part is counted once), so the tree never grows.
  static std::vector<Formula> merge(std::vector<Formula> operands, const MergeRule& rule) {
    std::map<std::uint64_t, std::vector<std::size_t>> groups;  // ordered: deterministic
    std::vector<std::optional<Formula>> keys(operands.size());
    for (std::size_t i = 0; i < operands.size(); ++i) {
      keys[i] = rule.key(operands[i]);
      if (keys[i]) groups[keys[i]->id()].push_back(i);
    }
    std::vector<Formula> out;
    std::vector<bool> used(operands.size(), false);
    for (auto& [id, members] : groups) {
      if (members.size() < 2) continue;
      std::vector<Formula> parts;
      for (std::size_t i : members) {
        parts.push_back(rule.part(operands[i]));
        used[i] = true;
      }
      std::optional<Formula> shared = keys[members.front()];
      out.push_back(rule.build(shared, std::move(parts)));
    }
    for (std::size_t i = 0; i < operands.size(); ++i) {
      if (!used[i]) out.push_back(operands[i]);
    }
    return out;
  }

  // Keys: the shared part of a mergeable operand. For unary merges the "shared" part is the
  // operator itself; a fixed formula (true) stands for it.
  static std::optional<Formula> key_if(Formula f, Op op) {
    if (f.is(op)) return Formula::tt();
    return std::nullopt;
  }
  static std::optional<Formula> key_if_nested(Formula f, Op outer, Op inner) {
    if (f.is(outer) && f.child(0).is(inner)) return Formula::tt();
    return std::nullopt;
  }
  static std::optional<Formula> key_left(Formula f, Op op) {
    if (f.is(op)) return f.child(0);
    return std::nullopt;
  }
  static std::optional<Formula> key_right(Formula f, Op op) {
    if (f.is(op)) return f.child(1);
    return std::nullopt;
  }
  static Formula child0(Formula f) { return f.child(0); }
  static Formula child1(Formula f) { return f.child(1); }
  static Formula grandchild(Formula f) { return f.child(0).child(0); }

  /// The merges of &: G f & G g = G(f & g), X f & X g = X(f & g), F G f & F G g = F G(f & g),
  /// (f U h) & (g U h) = (f & g) U h and likewise W; (h R f) & (h R g) = h R (f & g) and
  /// likewise M. All are distributivity laws of the semantics of G, X, U, W, R, M.
  static std::vector<Formula> merge_conjuncts(std::vector<Formula> ops) {
    static const MergeRule rules[] = {
        {[](Formula f) { return key_if_nested(f, Op::Finally, Op::Globally); },
         [](std::optional<Formula>, std::vector<Formula> p) {
           return Formula::F(Formula::G(Formula::And(std::move(p))));
         },
         grandchild},
        {[](Formula f) { return key_if(f, Op::Globally); },
         [](std::optional<Formula>, std::vector<Formula> p) {
           return Formula::G(Formula::And(std::move(p)));
         },
         child0},
        {[](Formula f) { return key_if(f, Op::Next); },
         [](std::optional<Formula>, std::vector<Formula> p) {
           return Formula::X(Formula::And(std::move(p)));
         },
         child0},
        {[](Formula f) { return key_right(f, Op::Until); },
         [](std::optional<Formula> h, std::vector<Formula> p) {
           return Formula::U(Formula::And(std::move(p)), *h);
         },
         child0},
        {[](Formula f) { return key_right(f, Op::WeakUntil); },
         [](std::optional<Formula> h, std::vector<Formula> p) {
           return Formula::W(Formula::And(std::move(p)), *h);
         },
         child0},
        {[](Formula f) { return key_left(f, Op::Release); },
         [](std::optional<Formula> h, std::vector<Formula> p) {
           return Formula::R(*h, Formula::And(std::move(p)));
         },
         child1},
        {[](Formula f) { return key_left(f, Op::StrongRelease); },
         [](std::optional<Formula> h, std::vector<Formula> p) {
           return Formula::M(*h, Formula::And(std::move(p)));
         },
         child1},
    };
    for (const MergeRule& rule : rules) ops = merge(std::move(ops), rule);
    return ops;
  }

  /// The merges of |, duals of those of &: F f | F g = F(f | g), X f | X g = X(f | g),
  /// G F f | G F g = G F(f | g), (h U f) | (h U g) = h U (f | g) and likewise W,
  /// (f R h) | (g R h) = (f | g) R h and likewise M.
  static std::vector<Formula> merge_disjuncts(std::vector<Formula> ops) {
    static const MergeRule rules[] = {
        {[](Formula f) { return key_if_nested(f, Op::Globally, Op::Finally); },
         [](std::optional<Formula>, std::vector<Formula> p) {
           return Formula::G(Formula::F(Formula::Or(std::move(p))));
         },
         grandchild},
        {[](Formula f) { return key_if(f, Op::Finally); },
         [](std::optional<Formula>, std::vector<Formula> p) {
           return Formula::F(Formula::Or(std::move(p)));
         },
         child0},
        {[](Formula f) { return key_if(f, Op::Next); },
         [](std::optional<Formula>, std::vector<Formula> p) {
           return Formula::X(Formula::Or(std::move(p)));
         },
         child0},
        {[](Formula f) { return key_left(f, Op::Until); },
         [](std::optional<Formula> h, std::vector<Formula> p) {
           return Formula::U(*h, Formula::Or(std::move(p)));
         },
         child1},
        {[](Formula f) { return key_left(f, Op::WeakUntil); },
         [](std::optional<Formula> h, std::vector<Formula> p) {
           return Formula::W(*h, Formula::Or(std::move(p)));
         },
         child1},
        {[](Formula f) { return key_right(f, Op::Release); },
         [](std::optional<Formula> h, std::vector<Formula> p) {
           return Formula::R(Formula::Or(std::move(p)), *h);
         },
         child0},
        {[](Formula f) { return key_right(f, Op::StrongRelease); },
         [](std::optional<Formula> h, std::vector<Formula> p) {
           return Formula::M(Formula::Or(std::move(p)), *h);
         },
         child0},
    };
    for (const MergeRule& rule : rules) ops = merge(std::move(ops), rule);
    return ops;
  }

  /// Drops each operand that the others make redundant: for &, g when the conjunction of the
  /// other operands implies g (f & g = f when f ⇒ g); for |, f when f implies the disjunction
  /// of the others (f | g = g). Operands are examined one at a time against those still kept,
  /// so of two equivalent operands one stays; the largest are examined first, so that of
  /// a | b | (a U b) it is a U b that goes.
  std::vector<Formula> drop_redundant(std::vector<Formula> ops, bool conjunction) {
    std::vector<std::size_t> order(ops.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::ranges::stable_sort(order, [&](std::size_t i, std::size_t j) {
      return ops[i].size() > ops[j].size();
    });
    std::vector<bool> dropped(ops.size(), false);
    for (std::size_t i : order) {
      std::vector<Formula> others;
      for (std::size_t j = 0; j < ops.size(); ++j) {
        if (j != i && !dropped[j]) others.push_back(ops[j]);
      }
      if (conjunction ? implies(Formula::And(std::move(others)), ops[i])
                      : implies(ops[i], Formula::Or(std::move(others)))) {
        dropped[i] = true;
      }
    }
    std::vector<Formula> kept;
    for (std::size_t i = 0; i < ops.size(); ++i) {
      if (!dropped[i]) kept.push_back(ops[i]);
    }
    return kept;
  }

  /// f & g = false when f ⇒ !g; f | g = true when !f ⇒ g.
  bool has_complementary_pair(const std::vector<Formula>& ops, bool conjunction) {
    for (std::size_t i = 0; i < ops.size(); ++i) {
      for (std::size_t j = 0; j < ops.size(); ++j) {
        if (i == j) continue;
        if (conjunction ? implies(ops[i], negation(ops[j])) : implies(negation(ops[i]), ops[j])) {
          return true;
        }
      }
    }
    return false;
  }

  /// The weak forms of | and their duals of &: (a U b) | G a = a W b, which is W's definition,
  /// and F(c & e) | G !c = !c W (c & e) for eventual operands e (the first c after which c & e
  /// holds also satisfies e, because e ≡ F e, so F(c & e) = !c U (c & e)); dually
  /// (a R b) & F a = a M b and G(!c | u) & F c = c M (!c | u) for universal u. A G a that found
  /// a partner is dropped (it is part of every W made from it). Each rewrite shrinks the tree.
  std::vector<Formula> weaken(std::vector<Formula> ops, bool conjunction) {
    const Op always = conjunction ? Op::Finally : Op::Globally;
    const Op strong = conjunction ? Op::Release : Op::Until;
    const Op eventually = conjunction ? Op::Globally : Op::Finally;
    const Op inner = conjunction ? Op::Or : Op::And;
    auto weak = [&](Formula a, Formula b) { return conjunction ? Formula::M(a, b) : Formula::W(a, b); };
    std::vector<bool> drop(ops.size(), false);
    bool changed = false;
    for (std::size_t i = 0; i < ops.size(); ++i) {
      if (!ops[i].is(always)) continue;
      const Formula a = ops[i].child(0);
      for (std::size_t j = 0; j < ops.size(); ++j) {
        if (j == i || drop[j]) continue;
        const Formula o = ops[j];
        if (o.is(strong) && o.child(0) == a) {
          ops[j] = weak(a, o.child(1));
        } else if (o.is(eventually) && o.child(0).is(inner) && closes_under(o.child(0), a, conjunction)) {
          ops[j] = weak(a, o.child(0));
        } else {
          continue;
        }
        drop[i] = changed = true;
      }
    }
    if (!conjunction) changed = guarded_wait(ops, drop) || changed;
    if (!changed) return ops;
    std::vector<Formula> kept;
    for (std::size_t i = 0; i < ops.size(); ++i) {
      if (!drop[i]) kept.push_back(ops[i]);
    }
    return kept;
  }

  /// G !b | ((x | (!b U d)) U b) = (x | (!b W d)) W b for a boolean d: before the first b the
  /// two inner forms agree (a G !b there would contradict that b), and if b never comes,
  /// G !b makes !b W d, hence the whole W, hold; G !b implies the W, so it goes. ("If b ever
  /// holds, then until it …", the response-chain patterns.) Marks the G !b in `drop`.
  bool guarded_wait(std::vector<Formula>& ops, std::vector<bool>& drop) {
    bool changed = false;
    for (std::size_t i = 0; i < ops.size(); ++i) {
      if (drop[i] || !ops[i].is(Op::Globally)) continue;
      const Formula not_b = ops[i].child(0);
      for (std::size_t j = 0; j < ops.size(); ++j) {
        const Formula o = ops[j];
        if (j == i || drop[j] || !o.is(Op::Until) || negation(o.child(1)) != not_b) continue;
        auto weakened = [&](Formula c) -> std::optional<Formula> {
          if (c.is(Op::Until) && c.child(0) == not_b && c.child(1).is_boolean()) {
            return Formula::W(c.child(0), c.child(1));
          }
          return std::nullopt;
        };
        const Formula a = o.child(0);
        std::optional<Formula> a_weak = weakened(a);
        if (!a_weak && a.is(Op::Or)) {
          std::vector<Formula> disjuncts;
          bool any = false;
          for (Formula c : a.children()) {
            const std::optional<Formula> w = weakened(c);
            any = any || w.has_value();
            disjuncts.push_back(w.value_or(c));
          }
          if (any) a_weak = Formula::Or(disjuncts);
        }
        if (!a_weak) continue;
        ops[j] = Formula::W(*a_weak, o.child(1));
        drop[i] = changed = true;
        break;
      }
    }
    return changed;
  }

  /// For |: x = c & e1 & … with !c = a and every other operand eventual; for &: x = c | u1 | …
  /// with !c = a and every other operand universal.
  bool closes_under(Formula x, Formula a, bool conjunction) {
    bool found = false;
    for (Formula c : x.children()) {
      if (!found && negation(c) == a) {
        found = true;
      } else if (!(conjunction ? c.is_universal() : c.is_eventual())) {
        return false;
      }
    }
    return found;
  }

  Formula simplify_and(std::vector<Formula> c) {
    Formula built = Formula::And(std::move(c));  // flattening, constants, sorting
    if (!built.is(Op::And)) return built;
    std::vector<Formula> ops(built.children().begin(), built.children().end());
    if (has_complementary_pair(ops, true)) return Formula::ff();
    return Formula::And(merge_conjuncts(weaken(drop_redundant(std::move(ops), true), true)));
  }

  Formula simplify_or(std::vector<Formula> c) {
    Formula built = Formula::Or(std::move(c));
    if (!built.is(Op::Or)) return built;
    std::vector<Formula> ops(built.children().begin(), built.children().end());
    if (has_complementary_pair(ops, false)) return Formula::tt();
    return Formula::Or(merge_disjuncts(weaken(drop_redundant(std::move(ops), false), false)));
  }

  // ---- syntactic implication ----

  Formula negation(Formula f) { return nnf_.negative(f); }

  bool implies_all(Formula f, std::span<const Formula> gs) {
    for (Formula g : gs) {
      if (!implies(f, g)) return false;
    }
    return true;
  }

  bool all_imply(std::span<const Formula> fs, Formula g) {
    for (Formula f : fs) {
      if (!implies(f, g)) return false;
    }
    return true;
  }

  bool implies_uncached(Formula f, Formula g) {
    // f ⇒ g1 & g2 iff f ⇒ g1 and f ⇒ g2; f1 | f2 ⇒ g iff f1 ⇒ g and f2 ⇒ g.
    if (g.is(Op::And)) return implies_all(f, g.children());
    if (f.is(Op::Or)) return all_imply(f.children(), g);
    if (g.is(Op::Or)) {
      for (Formula h : g.children()) {
        if (implies(f, h)) return true;
      }
    }
    if (f.is(Op::And)) {
      for (Formula h : f.children()) {
        if (implies(h, g)) return true;
      }
    }
    return implies_by_goal(f, g) || implies_by_hypothesis(f, g);
  }

  /// Rules decided by the shape of the conclusion g.
  bool implies_by_goal(Formula f, Formula g) {
    // A universal f satisfies f = G f, so f ⇒ h gives f ⇒ G h and f ⇒ X h.
    const bool universal = f.is_universal();
    switch (g.op()) {
      case Op::Finally:  // h ⇒ F h
        return implies(f, g.child(0));
      case Op::Globally:
        return universal && implies(f, g.child(0));
      case Op::Next:
        if (f.is(Op::Next) && implies(f.child(0), g.child(0))) return true;
        return universal && implies(f, g.child(0));
      case Op::Until: {  // b ⇒ a U b; U is monotonic in both operands
        Formula a = g.child(0), b = g.child(1);
        if (implies(f, b)) return true;
        if (shifted_until_implies(f, a, b)) return true;
        return f.is(Op::Until) && implies(f.child(0), a) && implies(f.child(1), b);
      }
      case Op::WeakUntil: {  // b ⇒ a W b; G a ⇒ a W b; c U d ⇒ c W d; W is monotonic
        Formula a = g.child(0), b = g.child(1);
        if (implies(f, b)) return true;
        if (universal && implies(f, a)) return true;
        return (f.is(Op::Until) || f.is(Op::WeakUntil)) && implies(f.child(0), a) &&
               implies(f.child(1), b);
      }
      case Op::Release: {  // a & b ⇒ a R b; G b ⇒ a R b; c M d ⇒ c R d; R is monotonic
        Formula a = g.child(0), b = g.child(1);
        if (implies(f, b) && (universal || implies(f, a))) return true;
        return (f.is(Op::Release) || f.is(Op::StrongRelease)) && implies(f.child(0), a) &&
               implies(f.child(1), b);
      }
      case Op::StrongRelease: {  // a & b ⇒ a M b; M is monotonic
        Formula a = g.child(0), b = g.child(1);
        if (implies(f, a) && implies(f, b)) return true;
        return f.is(Op::StrongRelease) && implies(f.child(0), a) && implies(f.child(1), b);
      }
      default:
        return false;
    }
  }

  /// X(c U d) ⇒ (X e) U b when c ⇒ e, d ⇒ e and d ⇒ b: if d holds first at j ≥ 1 (after c
  /// from 1), then b holds at j and e at 1 … j, which is X e at 0 … j − 1.
  bool shifted_until_implies(Formula f, Formula a, Formula b) {
    if (!f.is(Op::Next) || !f.child(0).is(Op::Until) || !a.is(Op::Next)) return false;
    const Formula c = f.child(0).child(0), d = f.child(0).child(1), e = a.child(0);
    return implies(d, b) && implies(d, e) && implies(c, e);
  }

  /// Rules decided by the shape of the hypothesis f.
  bool implies_by_hypothesis(Formula f, Formula g) {
    // An eventual g satisfies g = F g, so k ⇒ g gives F k ⇒ g and X k ⇒ g.
    const bool eventual = g.is_eventual();
    switch (f.op()) {
      case Op::Globally:  // G k ⇒ k
        return implies(f.child(0), g);
      case Op::Finally:
      case Op::Next:
        return eventual && implies(f.child(0), g);
      case Op::Until:  // c U d ⇒ c | d, and c U d ⇒ F d
        return implies(f.child(1), g) && (eventual || implies(f.child(0), g));
      case Op::WeakUntil:  // c W d ⇒ c | d
        return implies(f.child(0), g) && implies(f.child(1), g);
      case Op::Release:  // c R d ⇒ d
      case Op::StrongRelease:
        return implies(f.child(1), g);
      default:
        return false;
    }
  }

  NnfBuilder nnf_;
  std::unordered_map<Formula, Formula> pass_memo_;
  std::unordered_map<std::pair<std::uint64_t, std::uint64_t>, bool, PairHash> implies_memo_;
};

}  // namespace

Formula to_nnf(Formula f) { return NnfBuilder().positive(f); }

Formula negate_nnf(Formula f) { return NnfBuilder().negative(f); }

Formula simplify(Formula f, const SimplifyOptions& options) {
  Simplifier simplifier;
  return simplifier.run(options.nnf ? simplifier.nnf(f) : f);
}

bool implies(Formula f, Formula g) { return Simplifier().implies(f, g); }

}  // namespace tlmp::logic
