// The LTL → Büchi translator: exact sizes on known formulas (the paper's Example 1 gives 16
// states, as Gastin & Oddoux report), never more states than LTL2BA 1.3 on the pattern families
// and the small members of the scalable families of experiments/benchmarks/ltl, the semantics
// oracle `evaluate` against acceptance of random lasso words (with and without simulation,
// simplification and exclusive groups, and on the G / G F shapes the translator rewrites),
// f and !f never accepting a common word, the generalized automaton against an independent
// acceptance check, exclusive groups, and the limits.
#include "tlmp/automata/translate.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/emptiness.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/semantics.hpp"

#include "support/property.hpp"

using tlmp::automata::accepts;
using tlmp::automata::Buchi;
using tlmp::automata::Edge;
using tlmp::automata::StateId;
using tlmp::automata::Tgba;
using tlmp::automata::translate;
using tlmp::automata::translate_to_tgba;
using tlmp::automata::TranslateOptions;
using tlmp::automata::TranslationLimit;
using tlmp::automata::TranslationStats;
using tlmp::automata::Valuation;
using tlmp::logic::evaluate;
using tlmp::logic::Formula;
using tlmp::logic::LassoWord;
using tlmp::logic::Letter;
using tlmp::logic::OperatorWeights;

namespace {

Formula parse(const std::string& text) { return tlmp::logic::parse_formula_or_throw(text); }

StateId S(std::size_t i) { return StateId(static_cast<std::uint32_t>(i)); }

// ---- random instances: 2–4 propositions, formulas of up to 15 nodes, words with prefix ≤ 3
// and cycle ≤ 3 ----

constexpr std::size_t kMaxFormulaSize = 15;
constexpr std::size_t kWordsPerCase = 12;
/// RapidCheck cases per property: 200 × 12 words = 2,400 formula × word checks per run.
constexpr int kCases = 200;

std::vector<std::string> propositions(std::size_t n) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i) names.push_back(std::string(1, static_cast<char>('a' + i)));
  return names;
}

/// What one RapidCheck case works on: an engine seeded by RapidCheck, so that a failure is
/// reported with the seed that reproduces it.
struct Draw {
  std::uint64_t seed;
  std::mt19937_64 rng;
  std::vector<std::string> props;
  Formula formula;
};

Draw draw(const OperatorWeights& weights) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto num_props = *rc::gen::inRange<std::size_t>(2, 5);
  const auto size = *rc::gen::inRange<std::size_t>(1, kMaxFormulaSize + 1);
  std::mt19937_64 rng(seed);
  std::vector<std::string> props = propositions(num_props);
  const Formula f = tlmp::logic::random_formula(rng, props, size, weights);
  return Draw{seed, std::move(rng), std::move(props), f};
}

/// randltl's default weights or those of LTL without X (the paper's fragment), half and half.
OperatorWeights some_weights() {
  return *rc::gen::arbitrary<bool>() ? OperatorWeights::ltl() : OperatorWeights::ltl_without_next();
}

/// Keeps only the first member of each group that a letter makes true.
void respect_groups(Letter& letter, const std::vector<std::vector<std::string>>& groups) {
  for (const auto& group : groups) {
    bool seen = false;
    for (const std::string& name : group) {
      if (letter.contains(name)) {
        if (seen) letter.erase(name);
        seen = true;
      }
    }
  }
}

std::vector<LassoWord> words(Draw& d, const std::vector<std::vector<std::string>>& groups = {}) {
  std::vector<LassoWord> ws;
  for (std::size_t i = 0; i < kWordsPerCase; ++i) {
    LassoWord w = tlmp::logic::random_lasso_word(d.rng, d.props, 3, 3);
    for (Letter& l : w.prefix) respect_groups(l, groups);
    for (Letter& l : w.cycle) respect_groups(l, groups);
    ws.push_back(std::move(w));
  }
  return ws;
}

using tlmp::test::check_property;

/// The oracle property: the automaton of f accepts exactly the words on which f holds.
void check_oracle(const TranslateOptions& options,
                  const std::vector<std::vector<std::string>>& groups = {}) {
  Draw d = draw(some_weights());
  const Buchi a = translate(d.formula, options);
  for (const LassoWord& w : words(d, groups)) {
    RC_LOG() << "seed " << d.seed << ": f = " << d.formula << ", w = " << tlmp::logic::to_string(w)
             << "\n";
    RC_ASSERT(accepts(a, w) == evaluate(d.formula, w));
  }
}

// ---- an acceptance check for generalized automata, independent of the translator: the
// product with the positions of the lasso, then an SCC with an internal edge whose internal
// edges carry every mark ----

/// Position i of the word u v^ω: positions ≥ |u| + |v| wrap into the cycle.
std::size_t next_position(const LassoWord& w, std::size_t i) {
  const std::size_t n = w.prefix.size() + w.cycle.size();
  return i + 1 < n ? i + 1 : w.prefix.size();
}

bool tgba_accepts(const Tgba& t, const LassoWord& w) {
  const std::size_t positions = w.prefix.size() + w.cycle.size();
  auto letter_at = [&](std::size_t i) {
    const Letter& l = i < w.prefix.size() ? w.prefix[i] : w.cycle[i - w.prefix.size()];
    Valuation v = 0;
    for (std::size_t p = 0; p < t.propositions().size(); ++p) {
      if (l.contains(t.propositions()[p])) v |= Valuation{1} << p;
    }
    return v;
  };
  // Product vertices (state, position) reachable from the initial states.
  const std::size_t n = t.num_states() * positions;
  auto id = [&](std::size_t q, std::size_t i) { return q * positions + i; };
  std::vector<std::vector<std::pair<std::size_t, std::uint64_t>>> succ(n);
  for (std::size_t q = 0; q < t.num_states(); ++q) {
    for (std::size_t i = 0; i < positions; ++i) {
      for (const Edge& e : t.out(S(q))) {
        if (e.guard.matches(letter_at(i)))
          succ[id(q, i)].emplace_back(id(e.to.index(), next_position(w, i)), e.marks);
      }
    }
  }
  std::vector<bool> reachable(n, false);
  std::vector<std::size_t> stack;
  for (StateId s : t.initial_states()) {
    reachable[id(s.index(), 0)] = true;
    stack.push_back(id(s.index(), 0));
  }
  while (!stack.empty()) {
    const std::size_t v = stack.back();
    stack.pop_back();
    for (const auto& [u, m] : succ[v]) {
      if (!reachable[u]) {
        reachable[u] = true;
        stack.push_back(u);
      }
    }
  }
  // Forward reachability from every vertex (the products here are small).
  std::vector<std::vector<bool>> reach(n, std::vector<bool>(n, false));
  for (std::size_t v = 0; v < n; ++v) {
    std::vector<std::size_t> todo{v};
    while (!todo.empty()) {
      const std::size_t x = todo.back();
      todo.pop_back();
      for (const auto& [u, m] : succ[x]) {
        if (!reach[v][u]) {
          reach[v][u] = true;
          todo.push_back(u);
        }
      }
    }
  }
  const std::uint64_t all =
      t.num_sets() == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << t.num_sets()) - 1;
  for (std::size_t v = 0; v < n; ++v) {
    if (!reachable[v] || !reach[v][v]) continue;
    std::uint64_t marks = 0;
    for (std::size_t x = 0; x < n; ++x) {
      if (!(reach[v][x] && reach[x][v])) continue;
      for (const auto& [u, m] : succ[x]) {
        if (reach[v][u] && reach[u][v]) marks |= m;
      }
    }
    if (marks == all) return true;
  }
  return false;
}

// ---- the reference sizes of experiments/benchmarks/ltl/reference-sizes.tsv ----

struct Reference {
  std::string family;
  int n = 0;
  std::string formula;
  int ltl2ba_states = -1;  // -1: LTL2BA gave no automaton (timeout, …)
  int spot_states = -1;
};

std::vector<Reference> reference_sizes() {
  std::ifstream in(std::string(TLMP_BENCHMARKS_DIR) + "/ltl/reference-sizes.tsv");
  REQUIRE(in);
  std::vector<Reference> rows;
  std::string line;
  bool header = true;
  auto number = [](const std::string& cell) {
    return !cell.empty() && std::all_of(cell.begin(), cell.end(), ::isdigit) ? std::stoi(cell) : -1;
  };
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, '\t');) cells.push_back(cell);
    REQUIRE(cells.size() >= 7);
    rows.push_back(
        Reference{cells[0], std::stoi(cells[1]), cells[2], number(cells[3]), number(cells[6])});
  }
  return rows;
}

}  // namespace

// =============================================================================================
// Known sizes
// =============================================================================================

TEST_CASE("translate: exact sizes of small automata") {
  struct Row {
    const char* formula;
    std::size_t states;
    std::size_t accepting;
    std::size_t edges;
  };
  const std::vector<Row> rows = {
      {"F a", 2, 1, 3},
      {"G F a", 2, 1, 4},
      {"a U b", 2, 1, 3},
      {"G a", 1, 1, 1},
      {"F G a", 2, 1, 3},
      {"G(a -> F b)", 2, 1, 5},
      {"X a", 3, 1, 3},
      {"a R b", 2, 2, 3},
      {"true", 1, 1, 1},
      {"false", 1, 0, 0},
      {"F a & G !a", 1, 0, 0},  // unsatisfiable: the empty language keeps one initial state
      {"G F a & G F b", 3, 1, 8},
      // G(p0 & X F(p1 & X F p2)) = G p0 & G F p1 & G F p2 (the recurrence rewrites).
      {"G(p0 & X F(p1 & X F p2))", 3, 1, 8},
      // The paper's Example 1 (Fainekos et al., Sec. V): 16 states, as Gastin & Oddoux report.
      {"F area1 & F area2 & F area3 & F area4", 16, 1, 81},
  };
  for (const Row& row : rows) {
    INFO(row.formula);
    const Buchi a = translate(parse(row.formula));
    CHECK(a.num_states() == row.states);
    CHECK(a.num_accepting() == row.accepting);
    CHECK(a.num_edges() == row.edges);
    CHECK(a.initial_states().size() == 1);
  }
}

TEST_CASE("translate: benchmark formulas where the reductions reach Spot's sizes") {
  // Spot 2.12.1's sizes (experiments/benchmarks/ltl/reference-sizes.tsv), each reached by one
  // reduction; the language is checked against the oracle on random words.
  struct Row {
    const char* formula;
    std::size_t states;
  };
  const std::vector<Row> rows = {
      {"(p0 U p1) | G p0", 2},                    // hkrss 50: (f U g) | G f = f W g
      {"G !p1 | F(p1 & F p0)", 3},                // dac 8: F(c & e) | G !c = !c W (c & e)
      {"F p2 -> (p0 -> (!p2 U (p3 & !p2))) U p2", 3},  // dac 27: G !b | (.. !b U d ..) U b
      {"G(p1 -> (p3 & X(!p2 U p4) -> X(!p2 U (p4 & F p0))) U (p2 | G(p3 & X(!p2 U p4) -> "
       "X(!p2 U (p4 & F p0)))))",
       9},                                        // dac 45: f U (g | G f) = f W g
      {"(X p0 U p1) | !X(p0 U (p0 & p1))", 1},    // sb 12: valid by X(c U d) => X e U b
      {"!((G(p1 | F G p0) & G(p2 | F G !p0)) | G p1 | G p2)", 4},  // sb 24: absorption
      {"G((p0 & p1 & !p2 & X p2) -> X(p3 | X(!p1 | p3)))", 3},     // hkrss 29: safety minimised
      {"(F p1 | G p2) & (F p2 | G p3) & (F p3 | G p4) & (F p4 | G p5)", 41},  // gh-q 4 (Spot 42)
  };
  std::mt19937_64 rng(7);
  for (const Row& row : rows) {
    INFO(row.formula);
    const Formula f = parse(row.formula);
    const Buchi a = translate(f);
    CHECK(a.num_states() == row.states);
    std::vector<std::string> props;
    for (Formula ap : f.aps()) props.push_back(ap.ap_name());
    for (int i = 0; i < 200; ++i) {
      const LassoWord w = tlmp::logic::random_lasso_word(rng, props, 3, 3);
      INFO(tlmp::logic::to_string(w));
      REQUIRE(accepts(a, w) == evaluate(f, w));
    }
  }
}

TEST_CASE("translate: and-F and and-GF have 2^n and n + 1 states") {
  for (int n = 1; n <= 8; ++n) {
    std::vector<Formula> f;
    std::vector<Formula> gf;
    for (int i = 1; i <= n; ++i) {
      const Formula p = Formula::ap("p" + std::to_string(i));
      f.push_back(Formula::F(p));
      gf.push_back(Formula::G(Formula::F(p)));
    }
    INFO("n = " << n);
    const Buchi and_f = translate(Formula::And(f));
    CHECK(and_f.num_states() == std::size_t{1} << n);
    std::size_t three_to_n = 1;
    for (int i = 0; i < n; ++i) three_to_n *= 3;
    CHECK(and_f.num_edges() == three_to_n);  // from each state, each pending F is met now or not
    CHECK(translate(Formula::And(gf)).num_states() == static_cast<std::size_t>(n + 1));
  }
}

TEST_CASE("translate: never more states than LTL2BA 1.3 on the reference formulas") {
  // The pattern collections and the small members of the scalable families (the large ones
  // are the benchmark's job).
  const std::set<std::string> patterns = {"dac-patterns", "eh-patterns",    "sb-patterns",
                                          "p-patterns",   "hkrss-patterns", "robot"};
  std::size_t checked = 0;
  for (const Reference& r : reference_sizes()) {
    if (r.ltl2ba_states < 0) continue;
    if (!patterns.contains(r.family) && (r.n > 4 || r.ltl2ba_states > 100)) continue;
    INFO(r.family << " " << r.n << ": " << r.formula);
    const Buchi a = translate(parse(r.formula));
    CHECK(a.num_states() <= static_cast<std::size_t>(r.ltl2ba_states));
    ++checked;
  }
  CHECK(checked > 250);
}

TEST_CASE("translate: the proposition table is f's, in name order, then the groups' new names") {
  TranslateOptions options;
  options.exclusive = {{"zone", "b"}, {"c", "a", "x"}};
  const Buchi a = translate(parse("F b & G(c -> X a)"), options);
  CHECK(a.propositions() == std::vector<std::string>{"a", "b", "c", "zone", "x"});
  // Propositions that simplification removes stay in the table (G a & F !a is false).
  const Buchi empty = translate(parse("G a & F !a & F b"));
  CHECK(empty.propositions() == std::vector<std::string>{"a", "b"});
  CHECK(empty.num_edges() == 0);
  CHECK(translate(parse("F a")).name == "Fa");
}

TEST_CASE("translate: statistics of the stages") {
  TranslationStats stats;
  const Buchi a = translate(parse("G F a & G F b & F c"), {}, &stats);
  // States G F a, G F b, F c, and the literal states of the unfoldings are not needed.
  CHECK(stats.vwaa_states == 3);
  CHECK(stats.gba_sets == 3);
  CHECK(stats.gba_states == 2);
  CHECK(stats.gba_edges > 0);
  CHECK(stats.ba_states_before_simulation >= a.num_states());
}

TEST_CASE("translate: the same formula gives the same automaton") {
  const Formula f = parse("G(a -> F(b & X c)) & (d U e)");
  const Buchi x = translate(f);
  const Buchi y = translate(f);
  REQUIRE(x.num_states() == y.num_states());
  for (std::size_t s = 0; s < x.num_states(); ++s) {
    CHECK(x.is_accepting(S(s)) == y.is_accepting(S(s)));
    CHECK(
        std::equal(x.out(S(s)).begin(), x.out(S(s)).end(), y.out(S(s)).begin(), y.out(S(s)).end()));
  }
  CHECK(x.initial_states() == y.initial_states());
}

// =============================================================================================
// Exclusive groups
// =============================================================================================

TEST_CASE("translate: exclusive groups drop guards that need two members") {
  TranslateOptions options;
  options.exclusive = {{"area1", "area2", "area3", "area4"}};
  const Buchi a = translate(parse("F area1 & F area2 & F area3 & F area4"), options);
  CHECK(a.num_states() == 16);
  // A state with k areas still to visit: one of them now, or none (k + 1 edges, not 2^k).
  CHECK(a.num_edges() == 48);
  const std::uint64_t group = 0b1111;
  for (std::size_t s = 0; s < a.num_states(); ++s) {
    for (const Edge& e : a.out(S(s))) {
      CHECK(std::popcount(e.guard.pos & group) <= 1);
      // A positive member implies the negations of the others: they are not written.
      if ((e.guard.pos & group) != 0) CHECK((e.guard.neg & group) == 0);
    }
  }
  const LassoWord tour = tlmp::logic::parse_lasso_word_or_throw("area2; area1; {}; area4; (area3)");
  CHECK(accepts(a, tour));
  CHECK_FALSE(accepts(a, tlmp::logic::parse_lasso_word_or_throw("area2; area1; (area4)")));
}

TEST_CASE("translate: exclusive groups make contradictions of simultaneous members") {
  TranslateOptions options;
  options.exclusive = {{"a", "b"}};
  const Buchi a = translate(parse("F(a & b)"), options);
  CHECK(a.num_edges() == 0);
  CHECK(a.num_accepting() == 0);
  // G(a | b) & F !a: the letters are {a} or {b} only.
  const Buchi g = translate(parse("G(a | b) & F !a"), options);
  CHECK(accepts(g, tlmp::logic::parse_lasso_word_or_throw("a; (b)")));
  CHECK_FALSE(accepts(g, tlmp::logic::parse_lasso_word_or_throw("(a)")));
}

// =============================================================================================
// Limits
// =============================================================================================

TEST_CASE("translate: TranslationLimit instead of exhausting memory") {
  std::vector<Formula> fs;
  for (int i = 1; i <= 12; ++i) fs.push_back(Formula::F(Formula::ap("p" + std::to_string(i))));
  TranslateOptions options;
  options.max_states = 100;
  try {
    (void)translate(Formula::And(fs), options);
    FAIL("no TranslationLimit");
  } catch (const TranslationLimit& e) {
    const std::string what = e.what();
    CHECK(what.find("100") != std::string::npos);
    CHECK(what.find("generalized Büchi automaton") != std::string::npos);
  }
  CHECK_THROWS_AS(translate_to_tgba(Formula::And(fs), options), TranslationLimit);
  // The limit applies to the alternating automaton too.
  options.max_states = 5;
  Formula chain = Formula::ap("a");
  for (int i = 0; i < 10; ++i) chain = Formula::X(chain);
  CHECK_THROWS_WITH(translate(chain, options), Catch::Contains("alternating automaton"));
  options.max_states = 1'000'000;
  CHECK(translate(chain, options).num_states() == 12);
}

TEST_CASE("translate: too many propositions or eventualities") {
  std::vector<Formula> props;
  for (int i = 0; i < 65; ++i) props.push_back(Formula::ap("p" + std::to_string(i)));
  CHECK_THROWS_WITH(translate(Formula::F(Formula::And(props))),
                    Catch::Contains("65 atomic propositions") && Catch::Contains("64"));
  // 64 are fine.
  props.pop_back();
  CHECK(translate(Formula::F(Formula::And(props))).num_states() == 2);
  // Exclusive groups count too.
  TranslateOptions options;
  options.exclusive = {{"q1", "q2"}};
  CHECK_THROWS_AS(translate(Formula::F(Formula::And(props)), options), TranslationLimit);
  // 65 nested eventualities F(a & X F(a & X …)) need 65 acceptance sets.
  Formula nested = Formula::F(Formula::ap("b"));
  for (int i = 0; i < 64; ++i) {
    nested = Formula::F(Formula::And({Formula::ap(i % 2 == 0 ? "a" : "b"), Formula::X(nested)}));
  }
  TranslateOptions plain;
  plain.simplify_formula = false;
  CHECK_THROWS_WITH(translate(nested, plain), Catch::Contains("64 eventualities"));
}

// =============================================================================================
// The oracle
// =============================================================================================

TEST_CASE("translate agrees with evaluate on random formulas and words", "[property]") {
  check_property("default options", kCases, [] { check_oracle({}); });
  check_property("without simulation", kCases, [] {
    TranslateOptions options;
    options.simulation = false;
    check_oracle(options);
  });
  check_property("without formula simplification", kCases, [] {
    TranslateOptions options;
    options.simplify_formula = false;
    check_oracle(options);
  });
  check_property("with exclusive groups, on words that respect them", kCases, [] {
    TranslateOptions options;
    options.exclusive = {{"a", "b"}, {"c", "d"}};
    check_oracle(options, options.exclusive);
  });
  check_property("with one group of three, on words that respect it", kCases, [] {
    TranslateOptions options;
    options.exclusive = {{"a", "b", "c"}};
    check_oracle(options, options.exclusive);
  });
}

TEST_CASE("translate agrees with evaluate on recurrence and prefix-independent shapes",
          "[property]") {
  // The translator's own rewrites (G over &, G F of eventualities, G(f | u) = G f | u and
  // F(f & u) = F f & u for u = G F h or F G h) and the one-state G F construction: random
  // formulas seldom have these shapes, so they are built around random f, g, h.
  check_property("G / G F around random formulas", kCases, [] {
    Draw d = draw(some_weights());
    std::mt19937_64 rng(d.seed ^ 0x5bd1e995);
    const Formula g =
        tlmp::logic::random_formula(rng, d.props, 1 + rng() % 8, OperatorWeights::ltl());
    const Formula h =
        tlmp::logic::random_formula(rng, d.props, 1 + rng() % 6, OperatorWeights::ltl());
    const Formula f = d.formula;
    const Formula u = Formula::G(Formula::F(h));
    const Formula v = Formula::F(Formula::G(h));
    const std::vector<Formula> shapes = {
        Formula::G(Formula::And({g, Formula::X(Formula::F(h))})),
        Formula::G(Formula::F(Formula::And({g, Formula::F(h)}))),
        Formula::G(Formula::F(Formula::Or({g, Formula::X(Formula::F(h))}))),
        Formula::G(Formula::And({g, Formula::U(h, Formula::F(g))})),
        Formula::G(Formula::F(Formula::M(g, h))),
        Formula::G(Formula::Or({g, u})),
        Formula::F(Formula::And({g, v})),
        Formula::G(Formula::And({Formula::Or({g, v}), Formula::Or({f, u})})),
        Formula::And({Formula::F(Formula::And({g, u})), Formula::G(Formula::Or({h, v}))}),
        // F(x | y) = F x | F y to pull u and v out, then F g & F h absorb their twins
        Formula::And({Formula::F(g), Formula::F(h),
                      Formula::F(Formula::Or({Formula::And({g, u}), Formula::And({h, v})}))}),
        Formula::And({Formula::F(g), Formula::F(Formula::Or({Formula::And({g, v}),
                                                             Formula::And({f, Formula::F(Formula::G(Formula::Not(h)))})}))}),
    };
    const Formula shaped = shapes[*rc::gen::inRange<std::size_t>(0, shapes.size())];
    const Buchi a = translate(shaped);
    for (const LassoWord& w : words(d)) {
      RC_LOG() << "seed " << d.seed << ": f = " << shaped << ", w = " << tlmp::logic::to_string(w)
               << "\n";
      RC_ASSERT(accepts(a, w) == evaluate(shaped, w));
    }
  });
}

TEST_CASE("translate agrees with evaluate on chains of F and G and on the weak forms",
          "[property]") {
  // Initial configurations whose states imply each other (G g & F g) and configurations whose
  // language another contains ((F f | G g) & (F g | G h) & …), and the simplifier's weak forms
  // (f U g) | G f = f W g and F(f & F g) | G !f = !f W (f & F g), around random f, g, h.
  check_property("gh-q chains and weak forms around random formulas", kCases, [] {
    Draw d = draw(some_weights());
    std::mt19937_64 rng(d.seed ^ 0x9e3779b9);
    const Formula g =
        tlmp::logic::random_formula(rng, d.props, 1 + rng() % 6, OperatorWeights::ltl());
    const Formula h =
        tlmp::logic::random_formula(rng, d.props, 1 + rng() % 6, OperatorWeights::ltl());
    const Formula f = d.formula;
    auto link = [](Formula a, Formula b) { return Formula::Or({Formula::F(a), Formula::G(b)}); };
    const std::vector<Formula> shapes = {
        Formula::And({link(f, g), link(g, h), link(h, f)}),
        Formula::And({link(f, g), link(g, h), Formula::G(Formula::F(f))}),
        Formula::And({Formula::Or({Formula::G(Formula::F(f)), Formula::F(Formula::G(g))}),
                      Formula::Or({Formula::G(Formula::F(g)), Formula::F(Formula::G(h))})}),
        Formula::And({Formula::Or({Formula::U(f, g), Formula::G(h)}), link(h, g)}),
        Formula::Or({Formula::U(f, g), Formula::G(f)}),
        Formula::Or({Formula::F(Formula::And({f, Formula::F(g)})), Formula::G(Formula::Not(f))}),
        Formula::G(Formula::Or({h, Formula::F(Formula::And({f, Formula::F(g)})),
                                Formula::G(Formula::Not(f))})),
        Formula::And({Formula::R(f, g), Formula::F(f), link(g, h)}),
    };
    const Formula shaped = shapes[*rc::gen::inRange<std::size_t>(0, shapes.size())];
    const Buchi a = translate(shaped);
    for (const LassoWord& w : words(d)) {
      RC_LOG() << "seed " << d.seed << ": f = " << shaped << ", w = " << tlmp::logic::to_string(w)
               << "\n";
      RC_ASSERT(accepts(a, w) == evaluate(shaped, w));
    }
  });
}

TEST_CASE("translate: f and !f never accept a common word, and witnesses satisfy f", "[property]") {
  check_property("f and !f", kCases / 2, [] {
    Draw d = draw(some_weights());
    RC_LOG() << "seed " << d.seed << ": f = " << d.formula << "\n";
    const Buchi a = translate(d.formula);
    const Buchi b = translate(Formula::Not(d.formula));
    const auto common = tlmp::automata::intersection_witness(a, b);
    if (common) RC_LOG() << "common word " << tlmp::logic::to_string(*common) << "\n";
    RC_ASSERT(!common);
    if (const auto lasso = tlmp::automata::find_accepting_lasso(a)) {
      RC_ASSERT(evaluate(d.formula, tlmp::automata::word_of(a, *lasso)));
    }
  });
}

TEST_CASE("translate_to_tgba accepts the same language", "[property]") {
  check_property("generalized automaton against evaluate", kCases, [] {
    Draw d = draw(some_weights());
    const Tgba t = translate_to_tgba(d.formula);
    RC_PRE(t.num_states() <= 40);  // the closure in tgba_accepts is cubic
    for (const LassoWord& w : words(d)) {
      RC_LOG() << "seed " << d.seed << ": f = " << d.formula
               << ", w = " << tlmp::logic::to_string(w) << "\n";
      RC_ASSERT(tgba_accepts(t, w) == evaluate(d.formula, w));
    }
  });
}

TEST_CASE("translate_to_tgba: one acceptance set per eventuality") {
  const Tgba t = translate_to_tgba(parse("G F a & G F b"));
  CHECK(t.num_states() == 1);
  CHECK(t.num_sets() == 2);
  CHECK(t.num_edges() == 4);  // a & b, a, b, true: each marks the sets it meets
  CHECK(tgba_accepts(t, tlmp::logic::parse_lasso_word_or_throw("(a; b)")));
  CHECK_FALSE(tgba_accepts(t, tlmp::logic::parse_lasso_word_or_throw("b; (a)")));
  const Tgba empty = translate_to_tgba(parse("a & !a"));
  CHECK(empty.num_states() == 1);
  CHECK(empty.num_edges() == 0);
}
