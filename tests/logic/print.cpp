// The printers: golden outputs in every syntax; round trips through our parser (Spot, SPIN,
// and LaTeX/Unicode translated back) and through a small LBT reader defined here; SPIN itself
// must accept the SPIN spelling.
#include "tlmp/logic/print.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/semantics.hpp"

#include "support/property.hpp"

using tlmp::logic::Formula;
using tlmp::logic::Op;
using tlmp::logic::Syntax;
using tlmp::logic::to_string;

namespace {

Formula ap(const char* name) { return Formula::ap(name); }

/// One formula and its exact spelling in each syntax; `spin` is empty where SPIN syntax must
/// refuse the formula (a proposition SPIN cannot name).
struct Golden {
  Formula f;
  std::string spot;
  std::optional<std::string> spin;
  std::string lbt;
  std::string latex;
  std::string unicode;
};

std::vector<Golden> golden_table() {
  const Formula a = ap("a"), b = ap("b"), c = ap("c"), d = ap("d"), p = ap("p"), q = ap("q");
  using F = Formula;
  // clang-format off
  return {
    // constants, propositions, every unary operator
    {F::tt(), "true", "true", "t", R"(\top)", "⊤"},
    {F::ff(), "false", "false", "f", R"(\bot)", "⊥"},
    {a, "a", "a", "a", R"(\mathit{a})", "a"},
    {F::Not(a), "!a", "! a", "! a", R"(\lnot \mathit{a})", "¬a"},
    {F::X(a), "Xa", "X a", "X a", R"(\bigcirc \mathit{a})", "○a"},
    {F::G(F::F(a)), "GFa", "[] <> a", "G F a", R"(\Box \Diamond \mathit{a})", "□◇a"},
    {F::G(F::Not(a)), "G!a", "[] ! a", "G ! a", R"(\Box \lnot \mathit{a})", "□¬a"},
    {F::X(F::Not(a)), "X!a", "X ! a", "X ! a", R"(\bigcirc \lnot \mathit{a})", "○¬a"},
    {F::F(F::And({a, b})), "F(a & b)", "<>(a && b)", "F & a b",
     R"(\Diamond(\mathit{a} \land \mathit{b}))", "◇(a ∧ b)"},
    {F::X(F::U(a, b)), "X(a U b)", "X(a U b)", "X U a b",
     R"(\bigcirc(\mathit{a} \mathbin{\mathcal{U}} \mathit{b}))", "○(a U b)"},
    {F::Not(F::Or({a, b})), "!(a | b)", "!(a || b)", "! | a b",
     R"(\lnot(\mathit{a} \lor \mathit{b}))", "¬(a ∨ b)"},
    {F::Not(F::U(a, b)), "!(a U b)", "!(a U b)", "! U a b",
     R"(\lnot(\mathit{a} \mathbin{\mathcal{U}} \mathit{b}))", "¬(a U b)"},
    {F::U(F::Not(a), b), "!a U b", "! a U b", "U ! a b",
     R"(\lnot \mathit{a} \mathbin{\mathcal{U}} \mathit{b})", "¬a U b"},
    // n-ary operators, in operand order; & binds tighter than |
    {F::And({a, b, c}), "a & b & c", "a && b && c", "& a & b c",
     R"(\mathit{a} \land \mathit{b} \land \mathit{c})", "a ∧ b ∧ c"},
    {F::Or({a, F::And({b, c})}), "a | b & c", "a || (b && c)", "| a & b c",
     R"(\mathit{a} \lor \mathit{b} \land \mathit{c})", "a ∨ b ∧ c"},
    {F::And({F::Or({a, b}), c}), "c & (a | b)", "c && (a || b)", "& c | a b",
     R"(\mathit{c} \land (\mathit{a} \lor \mathit{b}))", "c ∧ (a ∨ b)"},
    {F::Or({a, b, F::And({c, d})}), "a | b | c & d", "a || b || (c && d)", "| a | b & c d",
     R"(\mathit{a} \lor \mathit{b} \lor \mathit{c} \land \mathit{d})", "a ∨ b ∨ c ∧ d"},
    {F::And({F::F(a), F::G(b)}), "Fa & Gb", "<> a && [] b", "& F a G b",
     R"(\Diamond \mathit{a} \land \Box \mathit{b})", "◇a ∧ □b"},
    {F::And({F::U(a, b), c}), "c & a U b", "c && (a U b)", "& c U a b",
     R"(\mathit{c} \land \mathit{a} \mathbin{\mathcal{U}} \mathit{b})", "c ∧ a U b"},
    {F::And({a, F::Implies(b, c)}), "a & (b -> c)", "a && (b -> c)", "& a i b c",
     R"(\mathit{a} \land (\mathit{b} \rightarrow \mathit{c}))", "a ∧ (b → c)"},
    // -> and <-> are right-associative, <-> binds loosest
    {F::Implies(a, F::Implies(b, c)), "a -> b -> c", "a -> (b -> c)", "i a i b c",
     R"(\mathit{a} \rightarrow \mathit{b} \rightarrow \mathit{c})", "a → b → c"},
    {F::Implies(F::Implies(a, b), c), "(a -> b) -> c", "(a -> b) -> c", "i i a b c",
     R"((\mathit{a} \rightarrow \mathit{b}) \rightarrow \mathit{c})", "(a → b) → c"},
    {F::Implies(F::Or({a, b}), F::And({c, d})), "a | b -> c & d", "(a || b) -> (c && d)",
     "i | a b & c d", R"(\mathit{a} \lor \mathit{b} \rightarrow \mathit{c} \land \mathit{d})",
     "a ∨ b → c ∧ d"},
    {F::Equiv(a, b), "a <-> b", "a <-> b", "e a b",
     R"(\mathit{a} \leftrightarrow \mathit{b})", "a ↔ b"},
    {F::Implies(F::Equiv(a, b), c), "(a <-> b) -> c", "(a <-> b) -> c", "i e a b c",
     R"((\mathit{a} \leftrightarrow \mathit{b}) \rightarrow \mathit{c})", "(a ↔ b) → c"},
    {F::Equiv(F::Implies(a, b), c), "c <-> a -> b", "c <-> (a -> b)", "e c i a b",
     R"(\mathit{c} \leftrightarrow \mathit{a} \rightarrow \mathit{b})", "c ↔ a → b"},
    {F::Equiv(F::Equiv(a, b), F::Equiv(c, d)), "(a <-> b) <-> c <-> d",
     "(a <-> b) <-> (c <-> d)", "e e a b e c d",
     R"((\mathit{a} \leftrightarrow \mathit{b}) \leftrightarrow \mathit{c} \leftrightarrow \mathit{d})",
     "(a ↔ b) ↔ c ↔ d"},
    // U R W M: one level, right-associative, tighter than &
    {F::U(a, F::U(b, c)), "a U b U c", "a U (b U c)", "U a U b c",
     R"(\mathit{a} \mathbin{\mathcal{U}} \mathit{b} \mathbin{\mathcal{U}} \mathit{c})", "a U b U c"},
    {F::U(F::U(a, b), c), "(a U b) U c", "(a U b) U c", "U U a b c",
     R"((\mathit{a} \mathbin{\mathcal{U}} \mathit{b}) \mathbin{\mathcal{U}} \mathit{c})",
     "(a U b) U c"},
    {F::U(a, F::R(b, c)), "a U b R c", "a U (b V c)", "U a V b c",
     R"(\mathit{a} \mathbin{\mathcal{U}} \mathit{b} \mathbin{\mathcal{R}} \mathit{c})", "a U b R c"},
    {F::U(F::R(a, b), c), "(a R b) U c", "(a V b) U c", "U V a b c",
     R"((\mathit{a} \mathbin{\mathcal{R}} \mathit{b}) \mathbin{\mathcal{U}} \mathit{c})",
     "(a R b) U c"},
    {F::U(F::Or({a, b}), F::And({c, d})), "(a | b) U (c & d)", "(a || b) U (c && d)",
     "U | a b & c d",
     R"((\mathit{a} \lor \mathit{b}) \mathbin{\mathcal{U}} (\mathit{c} \land \mathit{d}))",
     "(a ∨ b) U (c ∧ d)"},
    {F::G(F::Implies(p, F::F(q))), "G(p -> Fq)", "[](p -> <> q)", "G i p F q",
     R"(\Box(\mathit{p} \rightarrow \Diamond \mathit{q}))", "□(p → ◇q)"},
    // W and M; SPIN has neither and gets an equivalent formula repeating the smaller operand
    {F::W(a, b), "a W b", "b V (a || b)", "W a b",
     R"(\mathit{a} \mathbin{\mathcal{W}} \mathit{b})", "a W b"},
    {F::M(a, b), "a M b", "b U (a && b)", "M a b",
     R"(\mathit{a} \mathbin{\mathcal{M}} \mathit{b})", "a M b"},
    {F::W(F::G(a), F::F(b)), "Ga W Fb", "<> b V ([] a || <> b)", "W G a F b",
     R"(\Box \mathit{a} \mathbin{\mathcal{W}} \Diamond \mathit{b})", "□a W ◇b"},
    {F::W(a, F::U(b, c)), "a W b U c", "a U ((b U c) || [] a)", "W a U b c",
     R"(\mathit{a} \mathbin{\mathcal{W}} \mathit{b} \mathbin{\mathcal{U}} \mathit{c})", "a W b U c"},
    {F::M(a, F::U(b, c)), "a M b U c", "a V ((b U c) && <> a)", "M a U b c",
     R"(\mathit{a} \mathbin{\mathcal{M}} \mathit{b} \mathbin{\mathcal{U}} \mathit{c})", "a M b U c"},
    {F::M(F::U(b, c), a), "(b U c) M a", "a U ((b U c) && a)", "M U b c a",
     R"((\mathit{b} \mathbin{\mathcal{U}} \mathit{c}) \mathbin{\mathcal{M}} \mathit{a})",
     "(b U c) M a"},
    {F::W(F::And({a, b}), c), "(a & b) W c", "c V ((a && b) || c)", "W & a b c",
     R"((\mathit{a} \land \mathit{b}) \mathbin{\mathcal{W}} \mathit{c})", "(a ∧ b) W c"},
    // names: quotes, F/G/X prefixes, operator letters inside names, subscripts
    {F::F(ap("F1")), "F F1", std::nullopt, "F F1", R"(\Diamond \mathit{F}_{1})", "◇F1"},
    {F::X(ap("X0y")), "X X0y", std::nullopt, "X X0y", R"(\bigcirc \mathit{X0y})", "○X0y"},
    {F::G(ap("Fa")), "G\"Fa\"", std::nullopt, "G Fa", R"(\Box \mathit{Fa})", "□Fa"},
    {F::G(ap("Area")), "G Area", std::nullopt, "G Area", R"(\Box \mathit{Area})", "□Area"},
    {F::G(ap("_x")), "G _x", std::nullopt, "G _x", R"(\Box \mathit{\_x})", "□_x"},
    {F::F(ap("x y")), "F\"x y\"", std::nullopt, "F \"x y\"", R"(\Diamond \mathit{x\ y})",
     "◇\"x y\""},
    {ap("F1 area"), "\"F1 area\"", std::nullopt, "\"F1 area\"", R"(\mathit{F1\ area})",
     "\"F1 area\""},
    {F::U(ap("aUb"), b), "aUb U b", "aUb U b", "U aUb b",
     R"(\mathit{aUb} \mathbin{\mathcal{U}} \mathit{b})", "aUb U b"},
    {F::U(a, ap("Ub")), "a U Ub", std::nullopt, "U a Ub",
     R"(\mathit{a} \mathbin{\mathcal{U}} \mathit{Ub})", "a U Ub"},
    {F::F(ap("Ub")), "F Ub", std::nullopt, "F Ub", R"(\Diamond \mathit{Ub})", "◇Ub"},
    {F::U(ap("U"), ap("t")), "\"U\" U t", std::nullopt, "U \"U\" \"t\"",
     R"(\mathit{U} \mathbin{\mathcal{U}} \mathit{t})", "\"U\" U t"},
    {F::Or({a, ap("true")}), "a | \"true\"", std::nullopt, "| a true",
     R"(\mathit{a} \lor \mathit{true})", "a ∨ true"},
    {F::And({ap("area1"), ap("area_2")}), "area1 & area_2", "area1 && area_2",
     "& area1 area_2", R"(\mathit{area}_{1} \land \mathit{area\_}_{2})", "area1 ∧ area_2"},
    {F::F(ap("x12")), "Fx12", "<> x12", "F x12", R"(\Diamond \mathit{x}_{12})", "◇x12"},
  };
  // clang-format on
}

bool uses_weak_operators(Formula f) {
  if (f.is(Op::WeakUntil) || f.is(Op::StrongRelease)) return true;
  return std::ranges::any_of(f.children(), uses_weak_operators);
}

std::size_t count_operator(Formula f, Op op) {
  std::size_t n = f.is(op) ? 1 : 0;
  for (Formula c : f.children()) n += count_operator(c, op);
  return n;
}

using tlmp::test::check_property;

Formula random_formula_from_rc(const std::vector<std::string>& names, std::size_t max_size,
                               const tlmp::logic::OperatorWeights& weights = {}) {
  std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
  const auto size = *rc::gen::inRange<std::size_t>(1, max_size + 1);
  return tlmp::logic::random_formula(rng, names, size, weights);
}

// ---- an LBT reader, the oracle for the LBT printer (no module reads LBT) ----

class LbtReader {
 public:
  explicit LbtReader(std::string text) : text_(std::move(text)) {}

  /// The formula, or nothing if the text is not exactly one LBT formula.
  std::optional<Formula> read_all() {
    auto f = read();
    skip_spaces();
    if (!f || pos_ != text_.size()) return std::nullopt;
    return f;
  }

 private:
  void skip_spaces() {
    while (pos_ < text_.size() && text_[pos_] == ' ') ++pos_;
  }

  std::optional<std::string> token(bool& quoted) {
    skip_spaces();
    if (pos_ == text_.size()) return std::nullopt;
    quoted = text_[pos_] == '"';
    if (quoted) {
      const std::size_t close = text_.find('"', pos_ + 1);
      if (close == std::string::npos) return std::nullopt;
      std::string name = text_.substr(pos_ + 1, close - pos_ - 1);
      pos_ = close + 1;
      return name;
    }
    const std::size_t end = std::min(text_.find(' ', pos_), text_.size());
    std::string word = text_.substr(pos_, end - pos_);
    pos_ = end;
    return word;
  }

  std::optional<Formula> read() {
    bool quoted = false;
    const auto t = token(quoted);
    if (!t) return std::nullopt;
    if (quoted) return Formula::ap(*t);
    static const std::vector<std::pair<std::string, Op>> kOperators = {
        {"!", Op::Not},      {"X", Op::Next},  {"F", Op::Finally},   {"G", Op::Globally},
        {"&", Op::And},      {"|", Op::Or},    {"i", Op::Implies},   {"e", Op::Equiv},
        {"U", Op::Until},    {"V", Op::Release}, {"W", Op::WeakUntil}, {"M", Op::StrongRelease}};
    if (*t == "t") return Formula::tt();
    if (*t == "f") return Formula::ff();
    const auto op = std::ranges::find(kOperators, *t, &std::pair<std::string, Op>::first);
    if (op == kOperators.end()) return Formula::ap(*t);
    std::vector<Formula> operands;
    const std::size_t arity = tlmp::logic::is_unary(op->second) ? 1 : 2;
    for (std::size_t i = 0; i < arity; ++i) {
      auto operand = read();
      if (!operand) return std::nullopt;
      operands.push_back(*operand);
    }
    return Formula::make(op->second, operands);
  }

  std::string text_;
  std::size_t pos_ = 0;
};

std::optional<Formula> read_lbt(const std::string& text) { return LbtReader(text).read_all(); }

// ---- back to Spot syntax from the display syntaxes, to check their parentheses ----

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

/// Unicode to Spot syntax, for formulas over names that need no quotes in either.
std::string unicode_to_spot(std::string text) {
  const std::array<std::pair<const char*, const char*>, 10> kSymbols = {{{"¬", " ! "},
                                                                        {"∧", "&"},
                                                                        {"∨", "|"},
                                                                        {"→", "->"},
                                                                        {"↔", "<->"},
                                                                        {"○", " X "},
                                                                        {"◇", " F "},
                                                                        {"□", " G "},
                                                                        {"⊤", "true"},
                                                                        {"⊥", "false"}}};
  for (auto [from, to] : kSymbols) text = replace_all(text, from, to);
  return text;
}

/// LaTeX to Spot syntax, for formulas over identifiers: undo `\mathit{name\_}_{12}`.
std::string latex_to_spot(std::string text) {
  const std::array<std::pair<const char*, const char*>, 14> kCommands = {
      {{R"(\mathbin{\mathcal{U}})", "U"},
       {R"(\mathbin{\mathcal{R}})", "R"},
       {R"(\mathbin{\mathcal{W}})", "W"},
       {R"(\mathbin{\mathcal{M}})", "M"},
       {R"(\leftrightarrow)", "<->"},
       {R"(\rightarrow)", "->"},
       {R"(\lnot)", " ! "},
       {R"(\land)", "&"},
       {R"(\lor)", "|"},
       {R"(\bigcirc)", " X "},
       {R"(\Diamond)", " F "},
       {R"(\Box)", " G "},
       {R"(\top)", "true"},
       {R"(\bot)", "false"}}};
  for (auto [from, to] : kCommands) text = replace_all(text, from, to);
  static const std::regex kName(R"(\\mathit\{([^}]*)\}(_\{([0-9]+)\})?)");
  text = std::regex_replace(text, kName, "$1$3");
  return replace_all(text, R"(\_)", "_");
}

// ---- SPIN ----

/// Whether `spin -f formula` translates the formula to a never claim. The formulas hold no
/// single quote (SPIN names are identifiers).
bool spin_accepts(const std::string& formula) {
  const std::string command = "spin -f '" + formula + "' 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return false;
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe.get())) {
    output.append(buffer.data(), n);
  }
  const int status = pclose(pipe.release());
  return status == 0 && output.starts_with("never");
}

bool spin_is_installed() { return std::system("spin -V > /dev/null 2>&1") == 0; }

}  // namespace

TEST_CASE("golden outputs in every syntax") {
  const auto table = golden_table();
  REQUIRE(table.size() >= 25);
  for (const Golden& g : table) {
    INFO("Spot spelling expected: " << g.spot);
    CHECK(to_string(g.f) == g.spot);
    CHECK(to_string(g.f, Syntax::Spot) == g.spot);
    if (g.spin) {
      CHECK(to_string(g.f, Syntax::Spin) == *g.spin);
    } else {
      CHECK_THROWS_AS(to_string(g.f, Syntax::Spin), std::invalid_argument);
    }
    CHECK(to_string(g.f, Syntax::Lbt) == g.lbt);
    CHECK(to_string(g.f, Syntax::Latex) == g.latex);
    CHECK(to_string(g.f, Syntax::Unicode) == g.unicode);
  }
}

TEST_CASE("golden Spot and SPIN spellings parse back to the formula") {
  for (const Golden& g : golden_table()) {
    INFO("Spot spelling: " << g.spot);
    CHECK(tlmp::logic::parse_formula_or_throw(g.spot) == g.f);
    if (g.spin && !uses_weak_operators(g.f)) {
      INFO("SPIN spelling: " << *g.spin);
      CHECK(tlmp::logic::parse_formula_or_throw(*g.spin) == g.f);
    }
  }
  // The W and M rewrites are the documented ones.
  using F = Formula;
  const Formula a = ap("a"), b = ap("b"), c = ap("c");
  CHECK(tlmp::logic::parse_formula_or_throw(to_string(F::W(a, b), Syntax::Spin)) ==
        F::R(b, F::Or({a, b})));
  CHECK(tlmp::logic::parse_formula_or_throw(to_string(F::M(a, b), Syntax::Spin)) ==
        F::U(b, F::And({a, b})));
  CHECK(tlmp::logic::parse_formula_or_throw(to_string(F::W(a, F::U(b, c)), Syntax::Spin)) ==
        F::U(a, F::Or({F::U(b, c), F::G(a)})));
  CHECK(tlmp::logic::parse_formula_or_throw(to_string(F::M(a, F::U(b, c)), Syntax::Spin)) ==
        F::R(a, F::And({F::U(b, c), F::F(a)})));
}

TEST_CASE("golden LBT spellings read back to the formula") {
  for (const Golden& g : golden_table()) {
    INFO("LBT spelling: " << g.lbt);
    const auto read = read_lbt(g.lbt);
    REQUIRE(read.has_value());
    CHECK(*read == g.f);
  }
  CHECK_FALSE(read_lbt("& a").has_value());  // the reader itself rejects bad input
}

TEST_CASE("SPIN accepts the SPIN spelling") {
  REQUIRE(spin_is_installed());  // scripts/install-deps installs it
  // Syntax only: SPIN passes parenthesised propositional subformulas through to its output as
  // Promela text, so never claims of differently parenthesised inputs cannot be compared as
  // text. The Debian build of SPIN has no X ("expected predicate, saw 'X'").
  std::size_t accepted = 0;
  for (const Golden& g : golden_table()) {
    // SPIN takes ~10 s on (a <-> b) <-> (c <-> d): its translation of <-> is exponential.
    if (!g.spin || g.f.uses_next() || count_operator(g.f, Op::Equiv) > 2) continue;
    INFO("SPIN spelling: " << *g.spin);
    CHECK(spin_accepts(*g.spin));
    ++accepted;
  }
  CHECK(accepted >= 25);
  CHECK_FALSE(spin_accepts("a U"));  // the harness does see SPIN's errors
}

TEST_CASE("SPIN accepts the SPIN spelling of random formulas") {
  REQUIRE(spin_is_installed());
  // Small formulas without <->: SPIN's translation time grows quickly with size and with <->.
  auto weights = tlmp::logic::OperatorWeights::ltl_without_next();
  weights.weight[Op::Equiv] = 0;
  check_property("spin -f to_string(f, Spin) succeeds", 150, [&weights] {
    const Formula f = random_formula_from_rc({"a", "b", "c", "aUb", "x_1"}, 12, weights);
    const std::string spelling = to_string(f, Syntax::Spin);
    RC_LOG() << spelling << "\n";
    RC_ASSERT(spin_accepts(spelling));
  });
}

TEST_CASE("Spot syntax round-trips to the same node") {
  // Names chosen to hit the lexer's corner cases: F/G/X prefixes, operator letters inside
  // names and at their start, keywords, names that need quotes.
  const std::vector<std::string> names = {"a",  "b",    "F1",   "X0y", "Ub", "aUb",
                                          "_x", "true", "x y",  "U",   "Fa", "G"};
  check_property("parse(to_string(f)) == f", 1000, [&names] {
    const Formula f = random_formula_from_rc(names, 40);
    const std::string spelling = to_string(f, Syntax::Spot);
    RC_LOG() << spelling << "\n";
    const auto parsed = tlmp::logic::parse_formula(spelling);
    RC_ASSERT(std::holds_alternative<Formula>(parsed));
    RC_ASSERT(std::get<Formula>(parsed) == f);
  });
}

TEST_CASE("SPIN syntax parses back to an equivalent formula") {
  const std::vector<std::string> names = {"a", "b", "c", "aUb", "x_1"};
  check_property("parse(to_string(f, Spin)) is f, or equivalent with W and M", 1000, [&names] {
    const Formula f = random_formula_from_rc(names, 30);
    const std::string spelling = to_string(f, Syntax::Spin);
    RC_LOG() << spelling << "\n";
    const Formula g = tlmp::logic::parse_formula_or_throw(spelling);
    if (!uses_weak_operators(f)) RC_ASSERT(g == f);
    std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
    for (int i = 0; i < 20; ++i) {
      const auto w = tlmp::logic::random_lasso_word(rng, names, 4, 4);
      RC_ASSERT(tlmp::logic::evaluate(f, w) == tlmp::logic::evaluate(g, w));
    }
  });
}

TEST_CASE("LBT syntax reads back to the same node") {
  const std::vector<std::string> names = {"a", "b", "t", "f", "U", "x y", "F1", "true"};
  check_property("read_lbt(to_string(f, Lbt)) == f", 1000, [&names] {
    const Formula f = random_formula_from_rc(names, 40);
    const std::string spelling = to_string(f, Syntax::Lbt);
    RC_LOG() << spelling << "\n";
    const auto read = read_lbt(spelling);
    RC_ASSERT(read.has_value());
    RC_ASSERT(*read == f);
  });
}

TEST_CASE("LaTeX and Unicode are parenthesised like Spot syntax") {
  const std::vector<std::string> names = {"a", "b", "area1", "p_2", "x12"};
  check_property("Unicode and LaTeX translated back parse to f", 1000, [&names] {
    const Formula f = random_formula_from_rc(names, 30);
    const std::string unicode = to_string(f, Syntax::Unicode);
    const std::string latex = to_string(f, Syntax::Latex);
    RC_LOG() << unicode << "\n" << latex << "\n";
    RC_ASSERT(tlmp::logic::parse_formula_or_throw(unicode_to_spot(unicode)) == f);
    RC_ASSERT(tlmp::logic::parse_formula_or_throw(latex_to_spot(latex)) == f);
  });
}

TEST_CASE("SPIN syntax refuses names SPIN cannot read") {
  for (const char* name : {"Area", "F1", "_x", "1a", "x y", "a.b", "true", "false", "always",
                           "eventually", "until"}) {
    INFO("name " << name);
    const Formula f = Formula::F(Formula::ap(name));
    CHECK_THROWS_AS(to_string(f, Syntax::Spin), std::invalid_argument);
    CHECK_THROWS_WITH(to_string(f, Syntax::Spin),
                      Catch::Contains(std::string("\"") + name + "\"") &&
                          Catch::Contains("SPIN"));
  }
  CHECK_THROWS_WITH(to_string(ap("Area"), Syntax::Spin), Catch::Contains("lower-case"));
  CHECK_THROWS_WITH(to_string(ap("true"), Syntax::Spin), Catch::Contains("keyword"));
  // Deep inside a formula too.
  CHECK_THROWS_WITH(to_string(Formula::U(ap("a"), Formula::G(ap("B"))), Syntax::Spin),
                    Catch::Contains("\"B\""));
  // Lower-case identifiers are fine, digits and underscores and capitals after the first letter.
  CHECK(to_string(Formula::And({ap("a_B1"), ap("zone9")}), Syntax::Spin) == "a_B1 && zone9");
}

TEST_CASE("names without a quoted spelling") {
  // Our parser's and LBT's quoted names cannot hold '"' or a newline.
  const Formula f = Formula::F(ap("say \"hi\""));
  CHECK_THROWS_WITH(to_string(f, Syntax::Spot), Catch::Contains("say \"hi\"") &&
                                                    Catch::Contains("Spot"));
  CHECK_THROWS_AS(to_string(f, Syntax::Lbt), std::invalid_argument);
  CHECK_THROWS_AS(to_string(ap("two\nlines"), Syntax::Spot), std::invalid_argument);
  // Display syntaxes escape instead of failing.
  std::ostringstream out;
  out << f;
  CHECK(out.str() == R"(F"say \"hi\"")");
  CHECK(to_string(ap("two\nlines"), Syntax::Unicode) == R"("two\nlines")");
  CHECK(to_string(f, Syntax::Latex) == R"(\Diamond \mathit{say\ "hi"})");
}

TEST_CASE("LaTeX escapes special characters in names") {
  CHECK(to_string(ap("a#b$c%d&e{f}"), Syntax::Latex) == R"(\mathit{a\#b\$c\%d\&e\{f\}})");
  CHECK(to_string(ap("x^y~z\\"), Syntax::Latex) == R"(\mathit{x\hat{\ }y\sim{}z\backslash{}})");
  CHECK(to_string(ap("42"), Syntax::Latex) == R"(\mathit{42})");  // nothing to subscript
  CHECK(to_string(ap("p_10"), Syntax::Latex) == R"(\mathit{p\_}_{10})");
}

TEST_CASE("operator<< prints Spot syntax") {
  std::ostringstream out;
  out << Formula::U(ap("a"), Formula::F(ap("b"))) << ';' << Formula::G(ap("F1"));
  CHECK(out.str() == "a U Fb;G F1");
}

TEST_CASE("parse_syntax_name") {
  CHECK(tlmp::logic::parse_syntax_name("spot") == Syntax::Spot);
  CHECK(tlmp::logic::parse_syntax_name("spin") == Syntax::Spin);
  CHECK(tlmp::logic::parse_syntax_name("lbt") == Syntax::Lbt);
  CHECK(tlmp::logic::parse_syntax_name("latex") == Syntax::Latex);
  CHECK(tlmp::logic::parse_syntax_name("unicode") == Syntax::Unicode);
  for (const char* bad : {"", "Spot", "SPIN", "ltl2ba", "spot ", "tex", "utf8"}) {
    INFO("name '" << bad << "'");
    CHECK_THROWS_AS(tlmp::logic::parse_syntax_name(bad), std::invalid_argument);
    CHECK_THROWS_WITH(tlmp::logic::parse_syntax_name(bad),
                      Catch::Contains("unknown syntax") && Catch::Contains("spot, spin, lbt"));
  }
}

TEST_CASE("printing is linear in depth for deep formulas") {
  // kMaxFormulaDepth nested operators print without exhausting the stack, and nested W in SPIN
  // syntax does not double the output per level.
  Formula f = ap("p");
  for (unsigned i = 0; i + 1 < tlmp::logic::kMaxFormulaDepth; ++i) {
    f = (i % 2 == 0) ? Formula::W(ap("q"), f) : Formula::G(f);
  }
  const std::string spin = to_string(f, Syntax::Spin);
  CHECK(spin.size() < 20 * tlmp::logic::kMaxFormulaDepth);
  CHECK(to_string(f).size() < 10 * tlmp::logic::kMaxFormulaDepth);
  CHECK(tlmp::logic::parse_formula_or_throw(to_string(f)) == f);
}
