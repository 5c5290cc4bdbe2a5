#include "tlmp/logic/rewrite.hpp"

#include <cstddef>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/semantics.hpp"

using namespace tlmp::logic;

namespace {

Formula parse(std::string_view text) { return parse_formula_or_throw(text); }

// ---- random instances (the sizes the brief recommends: 2–4 propositions, formulas up to ~15
// nodes, words with prefix ≤ 3 and cycle ≤ 3) ----

/// Each RapidCheck case checks its formula(s) on this many words. RapidCheck runs 100 cases per
/// property by default, so every property below checks 100 × 12 = 1,200 formula × word cases
/// per run (more with RC_PARAMS="max_success=N").
constexpr std::size_t kWordsPerCase = 12;
constexpr std::size_t kMaxFormulaSize = 15;
constexpr std::size_t kMaxPrefix = 3;
constexpr std::size_t kMaxCycle = 3;

/// randltl's weights, except that a leaf is a proposition 80% of the time rather than a third:
/// with constants as likely as propositions, most random formulas collapse to true or false
/// under the smart constructors and exercise no rule.
OperatorWeights test_weights() {
  OperatorWeights w = OperatorWeights::ltl();
  w.weight[Op::Ap] = 8;
  return w;
}

std::vector<std::string> propositions(std::size_t n) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i) names.push_back(std::string(1, static_cast<char>('a' + i)));
  return names;
}

/// What one RapidCheck case works on: an engine seeded by RapidCheck (so that failures shrink
/// to a small seed, size and alphabet), the alphabet and a formula size.
struct Draw {
  std::mt19937_64 rng;
  std::vector<std::string> props;
  std::size_t size;
  OperatorWeights weights = test_weights();

  Formula formula(std::size_t n) { return random_formula(rng, props, n, weights); }
  Formula formula() { return formula(size); }
};

Draw draw(std::size_t max_size = kMaxFormulaSize) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto num_props = *rc::gen::inRange<std::size_t>(2, 5);
  const auto size = *rc::gen::inRange<std::size_t>(1, max_size + 1);
  return Draw{std::mt19937_64(seed), propositions(num_props), size};
}

std::vector<LassoWord> words(Draw& d) {
  std::vector<LassoWord> ws;
  for (std::size_t i = 0; i < kWordsPerCase; ++i) {
    ws.push_back(random_lasso_word(d.rng, d.props, kMaxPrefix, kMaxCycle));
  }
  return ws;
}

/// Replaces the propositions named in `by_name` by formulas.
Formula substitute(Formula f, const std::map<std::string, Formula>& by_name) {
  if (f.is(Op::Ap)) {
    auto it = by_name.find(f.ap_name());
    return it == by_name.end() ? f : it->second;
  }
  if (f.num_children() == 0) return f;
  std::vector<Formula> children;
  for (Formula c : f.children()) children.push_back(substitute(c, by_name));
  return Formula::make(f.op(), std::move(children));
}

/// A random formula whose operands repeat: a random skeleton over p, q, r with three random
/// formulas substituted for them. Plain random formulas rarely contain f and g with f ⇒ g;
/// these exercise absorption, the implication check and the merges much more often.
Formula random_shared_formula(Draw& d) {
  Formula skeleton = random_formula(d.rng, {"p", "q", "r"}, d.size, d.weights);
  std::map<std::string, Formula> parts;
  for (const char* name : {"p", "q", "r"}) parts.emplace(name, d.formula(1 + d.rng() % 5));
  return substitute(skeleton, parts);
}

/// Both kinds of random formulas, half and half.
Formula random_test_formula(Draw& d) {
  return d.rng() % 2 == 0 ? d.formula() : random_shared_formula(d);
}

// ---- table tests ----

struct Row {
  const char* input;
  const char* expected;
};

void check_table(const std::vector<Row>& rows, Formula (*rewrite)(Formula)) {
  for (const Row& row : rows) {
    INFO("input: " << row.input);
    CHECK(rewrite(parse(row.input)) == parse(row.expected));
  }
}

Formula simplify_default(Formula f) { return simplify(f); }

}  // namespace

// =============================================================================================
// Negation normal form
// =============================================================================================

TEST_CASE("to_nnf expands -> and <-> and pushes negations to the propositions") {
  check_table(
      {
          {"!(a & b)", "!a | !b"},
          {"!(a | b)", "!a & !b"},
          {"a -> b", "!a | b"},
          {"!(a -> b)", "a & !b"},
          {"a <-> b", "(a & b) | (!a & !b)"},
          {"!(a <-> b)", "(a & !b) | (!a & b)"},
          {"!X a", "X !a"},
          {"!F a", "G !a"},
          {"!G a", "F !a"},
          {"!(a U b)", "!a R !b"},
          {"!(a R b)", "!a U !b"},
          {"!(a W b)", "!a M !b"},
          {"!(a M b)", "!a W !b"},
          {"!!a", "a"},
          {"!true", "false"},
          {"!(F a -> G(b <-> c))", "F a & F((b & !c) | (!b & c))"},
          {"X(a -> F !b)", "X(!a | F !b)"},
          {"G(a U (b -> c))", "G(a U (!b | c))"},
          // Already in NNF: the same node comes back.
          {"(a U !b) & G F c", "(a U !b) & G F c"},
      },
      to_nnf);
}

TEST_CASE("negate_nnf is the NNF of the negation") {
  check_table(
      {
          {"a", "!a"},
          {"!a", "a"},
          {"true", "false"},
          {"a -> b", "a & !b"},
          {"a <-> b", "(a & !b) | (!a & b)"},
          {"G(a -> F b)", "F(a & G !b)"},
          {"a U (b W c)", "!a R (!b M !c)"},
          {"X(a M !b)", "X(!a W b)"},
      },
      negate_nnf);
}

TEST_CASE("to_nnf shares work across the DAG of nested <->") {
  // f_{n+1} = f_n <-> p_n: the tree of the NNF has about 2^n nodes, the DAG about 4n. Without
  // memoising both polarities this would take 2^40 steps.
  Formula f = Formula::ap("p0");
  for (int i = 1; i <= 40; ++i) f = Formula::Equiv(f, Formula::ap("p" + std::to_string(i)));
  Formula nnf = to_nnf(f);
  CHECK(nnf.is_in_nnf());
  CHECK(nnf.size() > (std::uint64_t{1} << 40));
  Formula neg = negate_nnf(f);
  CHECK(neg.is_in_nnf());
  CHECK(to_nnf(Formula::Not(f)) == neg);
  // simplify stays polynomial on it too and never grows it.
  Formula simplified = simplify(f);
  CHECK(simplified.size() <= nnf.size());
  // The oracle memoises on nodes too, so all four can be evaluated.
  LassoWord w = parse_lasso_word_or_throw("p0 p3 p17; (p1 p40; p2 p39)");
  const bool truth = evaluate(f, w);
  CHECK(evaluate(nnf, w) == truth);
  CHECK(evaluate(neg, w) == !truth);
  CHECK(evaluate(simplified, w) == truth);
}

TEST_CASE("NNF properties on random formulas") {
  rc::prop("to_nnf preserves the semantics and is in NNF", [] {
    Draw d = draw();
    Formula f = d.formula();
    Formula nnf = to_nnf(f);
    RC_LOG() << "f = " << f << ", nnf = " << nnf << "\n";
    RC_ASSERT(nnf.is_in_nnf());
    for (const LassoWord& w : words(d)) {
      RC_LOG() << "w = " << to_string(w) << "\n";
      RC_ASSERT(evaluate(nnf, w) == evaluate(f, w));
    }
  });
  rc::prop("negate_nnf is the negation and is in NNF", [] {
    Draw d = draw();
    Formula f = d.formula();
    Formula neg = negate_nnf(f);
    RC_LOG() << "f = " << f << ", negate_nnf = " << neg << "\n";
    RC_ASSERT(neg.is_in_nnf());
    RC_ASSERT(neg == to_nnf(Formula::Not(f)));
    for (const LassoWord& w : words(d)) {
      RC_LOG() << "w = " << to_string(w) << "\n";
      RC_ASSERT(evaluate(neg, w) == !evaluate(f, w));
    }
  });
  rc::prop("to_nnf is the identity on NNF formulas", [] {
    Draw d = draw();
    Formula nnf = to_nnf(d.formula());
    RC_ASSERT(to_nnf(nnf) == nnf);
  });
}

// =============================================================================================
// Simplification: one table row (or more) per rule, with its exact result
// =============================================================================================

TEST_CASE("simplify: boolean absorption and constants") {
  check_table(
      {
          {"a & (a | b)", "a"},
          {"a | (a & b)", "a"},
          {"(a | b) & (a | b | c)", "a | b"},
          {"!a & (a | !a)", "!a"},
          {"(a & b) | (a & b & c) | c", "(a & b) | c"},
          {"(a U b) | (!a R !b)", "true"},
      },
      simplify_default);
}

TEST_CASE("simplify: operands dropped by syntactic implication") {
  check_table(
      {
          // goal F h: f ⇒ h gives f ⇒ F h
          {"a & F(a | b)", "a"},
          {"a | F a", "F a"},
          // hypothesis G k: k ⇒ g gives G k ⇒ g
          {"G a & a", "G a"},
          {"G a | a", "a"},
          // goal G h (X h) from a universal f with f ⇒ h
          {"G a & G(a | b)", "G a"},
          {"G a & X(a | b)", "G a"},
          {"X a & X(a | b)", "X a"},
          // goal U: b ⇒ a U b; U is monotonic
          {"b & (a U b)", "b"},
          {"(a U b) & (a U (b | c))", "a U b"},
          // goal W: b ⇒ a W b, G a ⇒ a W b, a U b ⇒ a W b
          {"G a & (a W b)", "G a"},
          {"(a U b) | (a W b)", "a W b"},
          // goal R: a & b ⇒ a R b, G b ⇒ a R b, a M b ⇒ a R b
          {"(a & b) | (a R b)", "a R b"},
          {"G b & (a R b)", "G b"},
          {"(a M b) | (a R b)", "a R b"},
          // goal M: a & b ⇒ a M b
          {"(a & b) | (a M b)", "a M b"},
          // hypothesis F k / X k with an eventual conclusion
          {"F(a & b) | F a", "F a"},
          {"X a | F a", "F a"},
          // hypothesis U, W: a U b ⇒ a | b and ⇒ F b; a W b ⇒ a | b
          {"(a U b) | a | b", "a | b"},
          {"(a U b) | F b", "F b"},
          {"(a W b) | a | b", "a | b"},
          // hypothesis R, M: a R b ⇒ b, a M b ⇒ b
          {"(a R b) | b", "b"},
          {"(a M b) | b", "b"},
          // complementary operands: f ⇒ !g
          {"G a & F !a", "false"},
          {"F a | G !a", "true"},
          {"(a U b) & (!a R !b)", "false"},
      },
      simplify_default);
}

TEST_CASE("simplify: eventualities, universal formulas and X") {
  check_table(
      {
          {"F G F a", "G F a"},
          {"G F G a", "F G a"},
          {"F(a U F b)", "F b"},
          {"F(F a & F b)", "F a & F b"},
          {"G(G a | G b)", "G a | G b"},
          {"X G F a", "G F a"},
          {"X F G a", "F G a"},
          // X moves out of F and G, where it meets the other rules.
          {"F X a", "X F a"},
          {"G X a", "X G a"},
          {"F X (a U b)", "X F b"},
          {"G F X a", "G F a"},
          {"F X a | F X b", "X F(a | b)"},
      },
      simplify_default);
}

TEST_CASE("simplify: F over U and M, G over R and W") {
  check_table(
      {
          {"F(a U b)", "F b"},
          {"F(a M b)", "F(a & b)"},
          {"G(a R b)", "G b"},
          {"G(a W b)", "G(a | b)"},
      },
      simplify_default);
}

TEST_CASE("simplify: U, R, W, M") {
  check_table(
      {
          {"a U (a U b)", "a U b"},
          {"(a U b) U b", "a U b"},
          {"a R (a R b)", "a R b"},
          {"(a R b) R b", "a R b"},
          {"a W (a W b)", "a W b"},
          {"(a W b) W b", "a W b"},
          {"a M (a M b)", "a M b"},
          {"(a M b) M b", "a M b"},
          // f U g = g, f W g = g when f ⇒ g; f R g = g, f M g = g when g ⇒ f
          {"(a & b) U a", "a"},
          {"a U (a | b)", "a | b"},
          {"a W (a | b)", "a | b"},
          {"a R (a & b)", "a & b"},
          {"(a | b) M a", "a"},
          // !f ⇒ g: f U g = F g, f W g = true; f ⇒ !g: f R g = G g, f M g = false
          {"a U (!a | b)", "F(!a | b)"},
          {"a W (!a | b)", "true"},
          {"!b R b", "G b"},
          {"(a & !b) M b", "false"},
          // f U e = e for an eventuality, f R u = u for a universal formula
          {"a U F b", "F b"},
          {"a U G F b", "G F b"},
          {"a R G b", "G b"},
          {"a R F G b", "F G b"},
          // X f op X g = X(f op g)
          {"X a U X b", "X(a U b)"},
          {"X a R X b", "X(a R b)"},
          {"X a W X b", "X(a W b)"},
          {"X a M X b", "X(a M b)"},
          // the weak forms: (f U g) | G f = f W g, F(c & e) | G !c = !c W (c & e), and duals
          {"(a U b) | G a", "a W b"},
          {"a U (b | c | G a)", "a W (b | c)"},
          {"a R (b & F a)", "a M b"},
          {"G !b | ((c | (!b U d)) U b)", "(c | !b W d) W b"},
          {"G !b | ((c | (!b U (d & X d))) U b)", "G !b | ((c | (!b U (d & X d))) U b)"},
          {"(a U b) | (a U c) | G a | d", "a W (b | c) | d"},
          {"(a R b) & F a", "a M b"},
          {"F(a & F b) | G !a", "!a W (a & F b)"},
          {"G(!a | G b) & F a", "a M (!a | G b)"},
          {"F(a & b) | G !a", "F(a & b) | G !a"},   // b is not an eventuality
          // step contradictions: F(c | X d) with !c ⇒ d, G(c & X d) with d ⇒ !c
          {"F(a | b | X !a)", "true"},
          {"G(a & X !a)", "false"},
          {"G(a & X(!a | b))", "G(a & X(!a | b))"},
      },
      simplify_default);
}

TEST_CASE("simplify: distribution where it shrinks the formula") {
  check_table(
      {
          {"F a | F b", "F(a | b)"},
          {"G a & G b", "G(a & b)"},
          {"X a & X b", "X(a & b)"},
          {"X a | X b", "X(a | b)"},
          {"G F a | G F b", "G F(a | b)"},
          {"F G a & F G b", "F G(a & b)"},
          {"G F a & G F b", "G(F a & F b)"},
          {"(a U c) & (b U c)", "(a & b) U c"},
          {"(a U b) | (a U c)", "a U (b | c)"},
          {"(a R b) & (a R c)", "a R (b & c)"},
          {"(a R c) | (b R c)", "(a | b) R c"},
          {"(a W c) & (b W c)", "(a & b) W c"},
          {"(a W b) | (a W c)", "a W (b | c)"},
          {"(a M b) & (a M c)", "a M (b & c)"},
          {"(a M c) | (b M c)", "(a | b) M c"},
          // a group merges while the other operands stay
          {"F a | F b | c", "F(a | b) | c"},
          {"G a & G b & G c & (d U e)", "G(a & b & c) & (d U e)"},
          // cascades: the merged operand is simplified again
          {"F(a U b) | F c", "F(b | c)"},
          {"!(F a | F b)", "G(!a & !b)"},
          {"!G F a", "F G !a"},
      },
      simplify_default);
}

TEST_CASE("simplify without NNF keeps negations but still simplifies") {
  SimplifyOptions keep;
  keep.nnf = false;
  CHECK(simplify(parse("!(G a & G b)"), keep) == parse("!G(a & b)"));
  CHECK(simplify(parse("(a -> b) | F(c U d)"), keep) == parse("(a -> b) | F d"));
  CHECK(!simplify(parse("!(G a & G b)"), keep).is_in_nnf());
  CHECK(simplify(parse("!(G a & G b)")) == parse("F(!a | !b)"));
}

// =============================================================================================
// Simplification: properties on random formulas
// =============================================================================================

TEST_CASE("simplify properties on random formulas") {
  rc::prop("simplify preserves the semantics", [] {
    Draw d = draw();
    Formula f = random_test_formula(d);
    Formula s = simplify(f);
    RC_LOG() << "f = " << f << ", simplify = " << s << "\n";
    for (const LassoWord& w : words(d)) {
      RC_LOG() << "w = " << to_string(w) << "\n";
      RC_ASSERT(evaluate(s, w) == evaluate(f, w));
    }
  });
  rc::prop("simplify without NNF preserves the semantics and never grows", [] {
    Draw d = draw();
    Formula f = random_test_formula(d);
    SimplifyOptions keep;
    keep.nnf = false;
    Formula s = simplify(f, keep);
    RC_LOG() << "f = " << f << ", simplify = " << s << "\n";
    RC_ASSERT(s.size() <= f.size());
    for (const LassoWord& w : words(d)) {
      RC_LOG() << "w = " << to_string(w) << "\n";
      RC_ASSERT(evaluate(s, w) == evaluate(f, w));
    }
  });
  rc::prop("simplify gives NNF no larger than to_nnf", [] {
    Draw d = draw();
    Formula f = random_test_formula(d);
    Formula s = simplify(f);
    RC_LOG() << "f = " << f << ", simplify = " << s << "\n";
    RC_ASSERT(s.is_in_nnf());
    RC_ASSERT(s.size() <= to_nnf(f).size());
  });
  rc::prop("simplify is idempotent", [] {
    Draw d = draw();
    Formula f = random_test_formula(d);
    Formula s = simplify(f);
    RC_LOG() << "f = " << f << ", simplify = " << s << ", again = " << simplify(s) << "\n";
    RC_ASSERT(simplify(s) == s);
  });
}

// =============================================================================================
// Every rule, checked on random instances of its metavariables
// =============================================================================================

namespace {

/// A law lhs = rhs over the metavariables f, g, h (written as propositions and replaced by
/// random formulas). An implication p ⇒ q used by the syntactic implication check is written
/// p & q = p. Laws with a side condition are instantiated so that the condition holds
/// syntactically: "f U g = g if f ⇒ g" becomes (f & h) U (f | g) = f | g.
struct Law {
  const char* lhs;
  const char* rhs;
};

const Law kLaws[] = {
    // ---- NNF ----
    {"!(f & g)", "!f | !g"},
    {"!(f | g)", "!f & !g"},
    {"f -> g", "!f | g"},
    {"!(f -> g)", "f & !g"},
    {"f <-> g", "(f & g) | (!f & !g)"},
    {"!(f <-> g)", "(f & !g) | (!f & g)"},
    {"!X f", "X !f"},
    {"!F f", "G !f"},
    {"!G f", "F !f"},
    {"!(f U g)", "!f R !g"},
    {"!(f R g)", "!f U !g"},
    {"!(f W g)", "!f M !g"},
    {"!(f M g)", "!f W !g"},
    // ---- boolean absorption and complementary operands ----
    {"f & (f | g)", "f"},
    {"f | (f & g)", "f"},
    {"G f & F !f", "false"},
    {"F f | G !f", "true"},
    // ---- the implications of the syntactic implication check, as p & q = p ----
    {"f & F f", "f"},                                  // f ⇒ F f
    {"G f & f", "G f"},                                // G k ⇒ k
    {"G f & X f", "G f"},                              // universal u ⇒ h gives u ⇒ X h
    {"G(f & g) & G f", "G(f & g)"},                    // universal u ⇒ h gives u ⇒ G h
    {"F G f & G F f", "F G f"},
    {"X f & X(f | g)", "X f"},                         // X is monotonic
    {"g & (f U g)", "g"},                              // g ⇒ f U g
    {"(f U g) & ((f | h) U (g | h))", "f U g"},        // U is monotonic
    {"g & (f W g)", "g"},                              // g ⇒ f W g
    {"G f & (f W g)", "G f"},                          // G f ⇒ f W g
    {"(f U g) & (f W g)", "f U g"},                    // f U g ⇒ f W g
    {"(f W g) & ((f | h) W (g | h))", "f W g"},        // W is monotonic
    {"f & g & (f R g)", "f & g"},                      // f & g ⇒ f R g
    {"G g & (f R g)", "G g"},                          // G g ⇒ f R g
    {"(f M g) & (f R g)", "f M g"},                    // f M g ⇒ f R g
    {"(f R g) & ((f | h) R (g | h))", "f R g"},        // R is monotonic
    {"f & g & (f M g)", "f & g"},                      // f & g ⇒ f M g
    {"(f M g) & ((f | h) M (g | h))", "f M g"},        // M is monotonic
    {"F f & F(f | g)", "F f"},                         // k ⇒ e gives F k ⇒ e
    {"X F f & F f", "X F f"},                          // k ⇒ e gives X k ⇒ e
    {"(f U g) & (f | g)", "f U g"},                    // f U g ⇒ f | g
    {"(f U g) & F g", "f U g"},                        // f U g ⇒ F g
    {"X(f U (f & g)) & (X f U g)", "X(f U (f & g))"},  // X(c U d) ⇒ X e U b: c, d ⇒ e, d ⇒ b
    {"(X f U g) | X(!f R (!f | !g))", "true"},
    {"(f W g) & (f | g)", "f W g"},                    // f W g ⇒ f | g
    {"(f R g) & g", "f R g"},                          // f R g ⇒ g
    {"(f M g) & g", "f M g"},                          // f M g ⇒ g
    // ---- eventualities, universal formulas, X ----
    {"F G F f", "G F f"},                              // F e = e
    {"F(f U F g)", "f U F g"},
    {"F(F f & F g)", "F f & F g"},
    {"F(F f R F g)", "F f R F g"},
    {"G F G f", "F G f"},                              // G u = u
    {"G(G f | G g)", "G f | G g"},
    {"G(f R G g)", "f R G g"},
    {"X G F f", "G F f"},                              // X of a prefix-independent formula
    {"X F G f", "F G f"},
    {"F X f", "X F f"},
    {"G X f", "X G f"},
    {"F(f U g)", "F g"},
    {"F(f M g)", "F(f & g)"},
    {"G(f R g)", "G g"},
    {"G(f W g)", "G(f | g)"},
    // ---- U, R, W, M ----
    {"f U (f U g)", "f U g"},
    {"(f U g) U g", "f U g"},
    {"f R (f R g)", "f R g"},
    {"(f R g) R g", "f R g"},
    {"f W (f W g)", "f W g"},
    {"(f W g) W g", "f W g"},
    {"f M (f M g)", "f M g"},
    {"(f M g) M g", "f M g"},
    {"(f & h) U (f | g)", "f | g"},                    // f U g = g if f ⇒ g
    {"(f & h) W (f | g)", "f | g"},                    // f W g = g if f ⇒ g
    {"(f | h) R (f & g)", "f & g"},                    // f R g = g if g ⇒ f
    {"(f | h) M (f & g)", "f & g"},                    // f M g = g if g ⇒ f
    {"f U (!f | g)", "F(!f | g)"},                     // f U g = F g if !f ⇒ g
    {"f W (!f | g)", "true"},                          // f W g = true if !f ⇒ g
    {"(f & !g) R g", "G g"},                           // f R g = G g if f ⇒ !g
    {"(f & !g) M g", "false"},                         // f M g = false if f ⇒ !g
    {"f U F g", "F g"},                                // f U e = e
    {"f U G F g", "G F g"},
    {"f R G g", "G g"},                                // f R u = u
    {"f R F G g", "F G g"},
    {"X f U X g", "X(f U g)"},
    {"X f R X g", "X(f R g)"},
    {"X f W X g", "X(f W g)"},
    {"X f M X g", "X(f M g)"},
    // ---- distribution ----
    {"F f | F g", "F(f | g)"},
    {"G f & G g", "G(f & g)"},
    {"X f & X g", "X(f & g)"},
    {"X f | X g", "X(f | g)"},
    {"G F f | G F g", "G F(f | g)"},
    {"F G f & F G g", "F G(f & g)"},
    {"(f U h) & (g U h)", "(f & g) U h"},
    {"(f U g) | (f U h)", "f U (g | h)"},
    {"(f R g) & (f R h)", "f R (g & h)"},
    {"(f R h) | (g R h)", "(f | g) R h"},
    {"(f W h) & (g W h)", "(f & g) W h"},
    {"(f W g) | (f W h)", "f W (g | h)"},
    {"(f M g) & (f M h)", "f M (g & h)"},
    {"(f M h) | (g M h)", "(f | g) M h"},
    // ---- weak forms and step contradictions ----
    {"G !f | ((g | (!f U (a & !b))) U f)", "(g | (!f W (a & !b))) W f"},
    {"G !f | ((!f U a) U f)", "(!f W a) W f"},
    {"f U (g | G f)", "f W g"},
    {"f U G f", "G f"},
    {"f R (g & F f)", "f M g"},
    {"f R F f", "F f"},
    {"(f U g) | G f", "f W g"},
    {"(f U g) | (f U h) | G f", "f W (g | h)"},
    {"(f R g) & F f", "f M g"},
    {"F(f & F g) | G !f", "!f W (f & F g)"},           // F(c & e) = !c U (c & e)
    {"F(f & G F g & F h) | G !f", "!f W (f & G F g & F h)"},
    {"G(!f | G g) & F f", "f M (!f | G g)"},
    {"F(f | X !f)", "true"},                           // F(c | X d) valid when !c ⇒ d
    {"F(f | g | X(!f | h))", "true"},
    {"G(f & X !f)", "false"},                          // G(c & X d) unsatisfiable when d ⇒ !c
    {"G(f & g & X(!f & h))", "false"},
};

/// Metavariables are small random formulas: sizes up to 6 keep each side near size 15.
constexpr std::size_t kMaxMetavariableSize = 6;

}  // namespace

TEST_CASE("every rewrite rule holds and to_nnf and simplify are sound on its instances") {
  for (const Law& law : kLaws) {
    const Formula lhs_pattern = parse(law.lhs), rhs_pattern = parse(law.rhs);
    rc::prop(std::string(law.lhs) + " = " + law.rhs, [&] {
      Draw d = draw(kMaxMetavariableSize);
      std::map<std::string, Formula> meta;
      meta.emplace("f", d.formula());
      meta.emplace("g", d.formula(1 + d.rng() % kMaxMetavariableSize));
      meta.emplace("h", d.formula(1 + d.rng() % kMaxMetavariableSize));
      Formula lhs = substitute(lhs_pattern, meta), rhs = substitute(rhs_pattern, meta);
      // to_nnf and simplify on the rule's own shape, where their code for the rule runs.
      Formula nnf = to_nnf(lhs), simplified = simplify(lhs);
      RC_LOG() << "lhs = " << lhs << ", rhs = " << rhs << ", simplify(lhs) = " << simplified
               << "\n";
      RC_ASSERT(simplified.size() <= nnf.size());
      RC_ASSERT(simplify(simplified) == simplified);
      for (const LassoWord& w : words(d)) {
        RC_LOG() << "w = " << to_string(w) << "\n";
        const bool expected = evaluate(lhs, w);
        RC_ASSERT(evaluate(rhs, w) == expected);
        RC_ASSERT(evaluate(nnf, w) == expected);
        RC_ASSERT(evaluate(simplified, w) == expected);
      }
    });
  }
}

TEST_CASE("the law check instantiates the metavariables") {
  // Guards the machinery above against passing vacuously (laws compared as patterns).
  std::map<std::string, Formula> meta{{"f", parse("a & b")}, {"g", parse("F c")}};
  CHECK(substitute(parse("f U (g | h)"), meta) == parse("(a & b) U (F c | h)"));
}
