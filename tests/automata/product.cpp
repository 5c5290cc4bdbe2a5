// The product automaton A = D' × B (paper Sec. V, Def. 5, with the stutter rule of Def. 6 in
// its sound form): build_product against a brute-force oracle that enumerates Q' × S and all
// pairs of edges literally, restricted to what is reachable from (Start, s0), on random
// labelled graphs (two LTS shapes: plain int states, and strong ids with label ids) × automata
// translated from random formulas; the accepting and halting flags against `accepts` on copies
// of B started in s; find() on every pair; a hand-computed product; the paper's Example-1
// shape (four-region coverage on a grid); limits and malformed input.
#include "tlmp/automata/product.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <random>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/emptiness.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/core/strong_id.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/semantics.hpp"

#include "support/property.hpp"

using tlmp::automata::accepts;
using tlmp::automata::accepts_forever;
using tlmp::automata::Buchi;
using tlmp::automata::build_product;
using tlmp::automata::Cube;
using tlmp::automata::Edge;
using tlmp::automata::lettered_system;
using tlmp::automata::LetteredSystem;
using tlmp::automata::Product;
using tlmp::automata::ProductLimit;
using tlmp::automata::ProductStateId;
using tlmp::automata::ProductOptions;
using tlmp::automata::StateId;
using tlmp::automata::translate;
using tlmp::automata::TranslateOptions;
using tlmp::automata::Valuation;
using tlmp::automata::valuation_of;
using tlmp::logic::LassoWord;
using tlmp::logic::Letter;
using tlmp::test::check_property;

namespace {

StateId S(std::size_t i) { return StateId(static_cast<std::uint32_t>(i)); }

// ---- two labelled transition systems satisfying the concept ----

/// A plain graph with signed int states (lettered_system's integral path, no label ids).
struct PlainLts {
  std::vector<std::vector<int>> succ;
  std::vector<std::vector<std::string>> labels;
  std::vector<int> init;

  std::size_t num_states() const { return succ.size(); }
  const std::vector<int>& initial_states() const { return init; }
  const std::vector<int>& successors(int q) const { return succ.at(static_cast<std::size_t>(q)); }
  const std::vector<std::string>& label(int q) const {
    return labels.at(static_cast<std::size_t>(q));
  }
};

struct CellTag;
using CellId = tlmp::core::StrongId<CellTag>;

/// The same graph with strong ids, labels as string_views and label ids (lettered_system's
/// label_id path). Equal ids have equal labels, but equal labels may have different ids.
struct IdLts {
  std::vector<std::vector<CellId>> succ;
  std::vector<std::vector<std::string>> labels;
  std::vector<std::uint32_t> ids;
  std::vector<CellId> init;

  explicit IdLts(const PlainLts& plain, std::mt19937_64& rng) : labels(plain.labels) {
    for (const auto& row : plain.succ) {
      auto& out = succ.emplace_back();
      for (int q : row) out.emplace_back(static_cast<std::uint32_t>(q));
    }
    for (int q : plain.init) init.emplace_back(static_cast<std::uint32_t>(q));
    std::map<std::vector<std::string>, std::uint32_t> class_of;
    for (const auto& label : labels) {
      const auto c = class_of.try_emplace(label, class_of.size()).first->second;
      ids.push_back(2 * c + static_cast<std::uint32_t>(rng() % 2));
    }
  }

  std::size_t num_states() const { return succ.size(); }
  const std::vector<CellId>& initial_states() const { return init; }
  std::span<const CellId> successors(CellId q) const { return succ.at(q.index()); }
  std::vector<std::string_view> label(CellId q) const {
    const auto& names = labels.at(q.index());
    return {names.begin(), names.end()};
  }
  std::uint32_t label_id(CellId q) const { return ids.at(q.index()); }
};

static_assert(tlmp::automata::LabelledTransitionSystem<PlainLts>);
static_assert(tlmp::automata::LabelledTransitionSystem<IdLts>);

/// 1–7 states, up to 3 edges per state (self-loops and repeated edges included), each of
/// a, b, c in a label with probability 1/3 and a name no automaton knows ("zz") with 1/4,
/// 0–2 initial states (repeats possible).
PlainLts random_lts(std::mt19937_64& rng) {
  auto below = [&](std::size_t k) { return static_cast<std::size_t>(rng() % k); };
  PlainLts d;
  // Mostly small; a quarter up to 40 states, so that the pair bitset spans several 64-bit words
  // and the ids are ranks across words.
  const std::size_t n = 1 + below(below(4) == 0 ? 40 : 7);
  d.succ.resize(n);
  d.labels.resize(n);
  const std::size_t m = below(3 * n + 1);
  for (std::size_t k = 0; k < m; ++k) d.succ[below(n)].push_back(static_cast<int>(below(n)));
  for (auto& label : d.labels) {
    for (const char* name : {"a", "b", "c"}) {
      if (below(3) == 0) label.emplace_back(name);
    }
    if (below(4) == 0) label.emplace_back("zz");
  }
  const std::size_t k = below(3);
  for (std::size_t i = 0; i < k; ++i) d.init.push_back(static_cast<int>(below(n)));
  return d;
}

/// The automaton of a random formula over a, b (and c, half the time) of up to 10 nodes; the
/// formula's text goes to `formula` for the failure log.
Buchi random_automaton(std::mt19937_64& rng, std::string& formula) {
  std::vector<std::string> props = {"a", "b"};
  if (rng() % 2 == 0) props.emplace_back("c");
  const auto weights = rng() % 2 == 0 ? tlmp::logic::OperatorWeights::ltl_without_next()
                                      : tlmp::logic::OperatorWeights::ltl();
  const auto f = tlmp::logic::random_formula(rng, props, 1 + rng() % 10, weights);
  formula = tlmp::logic::to_string(f);
  return translate(f);
}

// ---- the oracle: Def. 5 enumerated literally ----

/// A product state as a pair; q == kStartQ is D's Start state.
constexpr long kStartQ = -1;
using Pair = std::pair<long, std::uint32_t>;
using PairEdge = std::pair<Pair, Pair>;

struct OracleProduct {
  std::set<Pair> states;                ///< reachable from Q'_0 × S_0
  std::set<PairEdge> edges;             ///< →_A between reachable states
};

/// All of Q' × S and every pair of a D' edge and a B edge whose guard reads h(q') (Def. 5),
/// then the part reachable from (Start, s0), s0 ∈ S0.
OracleProduct oracle_product(const PlainLts& d, const Buchi& b) {
  const long n = static_cast<long>(d.num_states());
  std::vector<Valuation> h(d.num_states());
  for (std::size_t q = 0; q < d.num_states(); ++q) {
    h[q] = valuation_of(b, Letter(d.labels[q].begin(), d.labels[q].end()));
  }
  std::set<PairEdge> all;
  for (long q = kStartQ; q < n; ++q) {
    const std::vector<int>& next = q == kStartQ ? d.init : d.succ[static_cast<std::size_t>(q)];
    for (std::size_t s = 0; s < b.num_states(); ++s) {
      for (int q2 : next) {
        for (const Edge& e : b.out(S(s))) {
          if (e.guard.matches(h[static_cast<std::size_t>(q2)])) {
            all.insert({{q, static_cast<std::uint32_t>(s)}, {q2, e.to.value()}});
          }
        }
      }
    }
  }
  OracleProduct o;
  std::deque<Pair> queue;
  for (StateId s0 : b.initial_states()) {
    const Pair p{kStartQ, s0.value()};
    if (o.states.insert(p).second) queue.push_back(p);
  }
  while (!queue.empty()) {
    const Pair p = queue.front();
    queue.pop_front();
    for (auto it = all.lower_bound({p, {kStartQ - 1, 0}}); it != all.end() && it->first == p;
         ++it) {
      o.edges.insert(*it);
      if (o.states.insert(it->second).second) queue.push_back(it->second);
    }
  }
  return o;
}

Pair pair_of(const Product& a, std::uint32_t p) {
  const long q = a.system[p] == Product::kStart ? kStartQ : static_cast<long>(a.system[p]);
  return {q, a.buchi[p]};
}

/// A copy of b whose only initial state is s.
Buchi started_in(const Buchi& b, StateId s) {
  Buchi c(b.propositions());
  for (std::size_t i = 0; i < b.num_states(); ++i) c.add_state(b.is_accepting(S(i)));
  for (std::size_t i = 0; i < b.num_states(); ++i) {
    for (const Edge& e : b.out(S(i))) c.add_edge(e.from, e.to, e.guard);
  }
  c.add_initial(s);
  return c;
}

/// Whether B accepts label^ω from s, by `accepts` on the lasso word ({label})^ω.
bool oracle_accepts_forever(const Buchi& b, StateId s, const Letter& label) {
  return accepts(started_in(b, s), LassoWord{{}, {label}});
}

/// Everything build_product promises, checked against the oracle; `where` is logged.
void check_product(const PlainLts& d, const Buchi& b, const LetteredSystem& ls, const Product& a) {
  const OracleProduct o = oracle_product(d, b);
  // States: exactly the reachable pairs, each once, Start states first and initial.
  RC_ASSERT(a.num_states() == o.states.size());
  RC_ASSERT(a.system.size() == a.buchi.size());
  RC_ASSERT(a.system_states == d.num_states());
  RC_ASSERT(a.buchi_states == b.num_states());
  std::set<Pair> states;
  for (std::uint32_t p = 0; p < a.num_states(); ++p) states.insert(pair_of(a, p));
  RC_ASSERT(states == o.states);
  std::set<std::uint32_t> distinct_initial;
  for (StateId s0 : b.initial_states()) distinct_initial.insert(s0.value());
  RC_ASSERT(a.initial.size() == distinct_initial.size());
  for (std::uint32_t i = 0; i < a.initial.size(); ++i) RC_ASSERT(a.initial[i] == ProductStateId(i));
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    RC_ASSERT((a.system[p] == Product::kStart) == (p < a.initial.size()));
  }
  // After the Start states, the ids follow the (q, s) order.
  for (std::uint32_t p = static_cast<std::uint32_t>(a.initial.size()) + 1; p < a.num_states(); ++p) {
    RC_ASSERT(pair_of(a, p - 1) < pair_of(a, p));
  }
  // Edges: the same set, without duplicates.
  RC_ASSERT(a.graph.num_vertices() == a.num_states());
  std::set<PairEdge> edges;
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    for (std::uint32_t t : a.graph.successors(p)) edges.insert({pair_of(a, p), pair_of(a, t)});
  }
  RC_ASSERT(edges == o.edges);
  RC_ASSERT(a.num_edges() == o.edges.size());
  // Flags: F_A = Q' × F; halting iff B accepts h(q)^ω from s (never for Start).
  RC_ASSERT(a.accepting.size() == a.num_states());
  RC_ASSERT(a.halting.size() == a.num_states());
  std::size_t halting = 0;
  for (std::uint32_t p = 0; p < a.num_states(); ++p) {
    const auto [q, s] = pair_of(a, p);
    RC_ASSERT(static_cast<bool>(a.accepting[p]) == b.is_accepting(S(s)));
    bool expected = false;
    if (q != kStartQ) {
      const auto& names = d.labels[static_cast<std::size_t>(q)];
      expected = oracle_accepts_forever(b, S(s), Letter(names.begin(), names.end()));
    }
    RC_ASSERT(static_cast<bool>(a.halting[p]) == expected);
    if (expected) ++halting;
  }
  RC_ASSERT(a.num_halting() == halting);
  // find: every real pair, reachable or not.
  for (std::uint32_t q = 0; q < d.num_states(); ++q) {
    for (std::uint32_t s = 0; s < b.num_states(); ++s) {
      const auto p = a.find(q, S(s));
      RC_ASSERT(p.has_value() == o.states.contains(Pair{q, s}));
      if (p) RC_ASSERT(pair_of(a, p->value()) == (Pair{q, s}));
    }
  }
  // The state and edge arrays, and a bit per (q, s) pair in the pair index.
  RC_ASSERT(a.memory_bytes() >= 4 * (3 * a.num_states() + a.num_edges()) +
                                    d.num_states() * b.num_states() / 8);
  // The lettered system: D's edges in order, the letter of each label, distinct letters.
  RC_ASSERT(ls.graph.num_vertices() == d.num_states());
  for (std::uint32_t q = 0; q < d.num_states(); ++q) {
    const auto succ = ls.graph.successors(q);
    RC_ASSERT(std::equal(succ.begin(), succ.end(), d.succ[q].begin(), d.succ[q].end(),
                         [](std::uint32_t x, int y) { return x == static_cast<std::uint32_t>(y); }));
    const Letter label(d.labels[q].begin(), d.labels[q].end());
    RC_ASSERT(ls.letters.at(ls.letter[q]) == valuation_of(b, label));
  }
  RC_ASSERT(std::set<Valuation>(ls.letters.begin(), ls.letters.end()).size() == ls.letters.size());
  RC_ASSERT(ls.initial.size() == d.init.size());
  for (std::size_t i = 0; i < d.init.size(); ++i) {
    RC_ASSERT(ls.initial[i] == static_cast<std::uint32_t>(d.init[i]));
  }
}

}  // namespace

// ---- random systems × random automata ----

TEST_CASE("build_product agrees with the Def. 5 oracle on random systems and automata") {
  check_property("plain int LTS", 300, [] {
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    std::mt19937_64 rng(seed);
    const PlainLts d = random_lts(rng);
    std::string f;
    const Buchi b = random_automaton(rng, f);
    RC_LOG() << "seed " << seed << ", f = " << f << "\n";
    const LetteredSystem ls = lettered_system(d, b);
    check_product(d, b, ls, build_product(ls, b));
  });
  check_property("strong-id LTS with label ids", 200, [] {
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    std::mt19937_64 rng(seed);
    const PlainLts d = random_lts(rng);
    const IdLts id_lts(d, rng);
    std::string f;
    const Buchi b = random_automaton(rng, f);
    RC_LOG() << "seed " << seed << ", f = " << f << "\n";
    const LetteredSystem ls = lettered_system(id_lts, b);
    check_product(d, b, ls, build_product(ls, b));
  });
}

TEST_CASE("accepts_forever agrees with accepts on the constant word") {
  check_property("letter^ω accepted from s", 300, [] {
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    std::mt19937_64 rng(seed);
    std::string f;
    const Buchi b = random_automaton(rng, f);
    RC_LOG() << "seed " << seed << ", f = " << f << "\n";
    const std::size_t k = b.propositions().size();
    for (Valuation v = 0; v < (Valuation{1} << k); ++v) {
      const std::vector<bool> result = accepts_forever(b, v);
      RC_ASSERT(result.size() == b.num_states());
      const Letter letter = tlmp::automata::letter_of(b, v);
      for (std::size_t s = 0; s < b.num_states(); ++s) {
        RC_ASSERT(static_cast<bool>(result[s]) == oracle_accepts_forever(b, S(s), letter));
      }
    }
  });
}

// ---- a product computed by hand ----

TEST_CASE("build_product on a hand-computed example") {
  // B: 0 --true--> 0, 0 --a--> 1 (twice: guards a and a&!b reach the same target), 1 accepting
  // with 1 --true--> 1. D: 0 {a} -> 1 {} (the edge given twice) -> 0; Q0 = {0}.
  Buchi b({"a", "b"});
  b.add_state(false);
  b.add_state(true);
  b.add_edge(S(0), S(0), Cube::top());
  b.add_edge(S(0), S(1), Cube{0b01, 0});
  b.add_edge(S(0), S(1), Cube{0b01, 0b10});
  b.add_edge(S(1), S(1), Cube::top());
  b.add_initial(S(0));
  PlainLts d{{{1, 1}, {0}}, {{"a"}, {}}, {0}};
  const Product a = build_product(lettered_system(d, b), b);
  // (Start,0)=0 → (0,0)=1, (0,1)=2; (0,0) → (1,0)=3; (0,1) → (1,1)=4; (1,0) → (0,0), (0,1);
  // (1,1) → (0,1).
  CHECK(a.system == std::vector<std::uint32_t>{Product::kStart, 0, 0, 1, 1});
  CHECK(a.buchi == std::vector<std::uint32_t>{0, 0, 1, 0, 1});
  CHECK(a.initial == std::vector<ProductStateId>{ProductStateId(0)});
  CHECK(a.graph.offsets == std::vector<std::uint32_t>{0, 2, 3, 4, 6, 7});
  CHECK(a.graph.targets == std::vector<std::uint32_t>{1, 2, 3, 4, 1, 2, 2});
  CHECK(a.accepting == std::vector<bool>{false, false, true, false, true});
  // Halting in 0 (label a) is accepted from B's 0 (via 1) and 1; in 1 (label {}) only from 1.
  CHECK(a.halting == std::vector<bool>{false, true, true, false, true});
  CHECK(a.num_halting() == 3);
  CHECK(a.find(0, S(0)) == ProductStateId(1));
  CHECK(a.find(1, S(1)) == ProductStateId(4));
  CHECK_THROWS_AS(a.find(2, S(0)), std::out_of_range);
  CHECK_THROWS_AS(a.find(Product::kStart, S(0)), std::out_of_range);
  CHECK_THROWS_AS(a.find(0, S(2)), std::out_of_range);
}

// ---- the paper's Example-1 shape ----

namespace {

/// A w × h grid of cells, 4-connected, the corners labelled a, b, c, d, starting in cell 1+w.
PlainLts grid(int w, int h) {
  PlainLts d;
  d.succ.resize(static_cast<std::size_t>(w * h));
  d.labels.resize(d.succ.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      auto& out = d.succ[static_cast<std::size_t>(y * w + x)];
      if (x > 0) out.push_back(y * w + x - 1);
      if (x + 1 < w) out.push_back(y * w + x + 1);
      if (y > 0) out.push_back((y - 1) * w + x);
      if (y + 1 < h) out.push_back((y + 1) * w + x);
    }
  }
  d.labels[0] = {"a"};
  d.labels[static_cast<std::size_t>(w - 1)] = {"b"};
  d.labels[static_cast<std::size_t>((h - 1) * w)] = {"c"};
  d.labels[static_cast<std::size_t>(h * w - 1)] = {"d"};
  d.init = {1 + w};
  return d;
}

Buchi coverage_automaton() {
  TranslateOptions options;
  options.exclusive = {{"a", "b", "c", "d"}};
  return translate(tlmp::logic::parse_formula_or_throw("F a & F b & F c & F d"), options);
}

/// check_product outside RapidCheck: RC_ASSERT throws, which Catch reports.
void require_product_matches(const PlainLts& d, const Buchi& b, const Product& a) {
  REQUIRE_NOTHROW(check_product(d, b, lettered_system(d, b), a));
}

}  // namespace

TEST_CASE("four-region coverage on a grid (the paper's Example-1 shape)") {
  const Buchi b = coverage_automaton();
  REQUIRE(b.num_states() == 16);
  const PlainLts d = grid(5, 4);
  const LetteredSystem ls = lettered_system(d, b);
  const Product a = build_product(ls, b);
  const OracleProduct o = oracle_product(d, b);
  CHECK(a.num_states() == o.states.size());
  CHECK(a.num_edges() == o.edges.size());
  require_product_matches(d, b, a);
  // Some reachable state has every region visited and may halt; no Start state halts.
  CHECK(a.num_halting() > 0);
  CHECK_FALSE(a.halting[0]);
  INFO("product: " << a.num_states() << " states, " << a.num_edges() << " edges");
}

// ---- limits and bad input ----

TEST_CASE("build_product throws ProductLimit beyond max_states") {
  const Buchi b = coverage_automaton();
  const PlainLts d = grid(4, 4);
  const LetteredSystem ls = lettered_system(d, b);
  const std::size_t reachable = oracle_product(d, b).states.size();
  REQUIRE(reachable > 10);
  ProductOptions options;
  options.max_states = reachable;
  CHECK(build_product(ls, b, options).num_states() == reachable);
  options.max_states = reachable - 1;
  CHECK_THROWS_AS(build_product(ls, b, options), ProductLimit);
  options.max_states = 10;
  CHECK_THROWS_WITH(build_product(ls, b, options),
                    Catch::Contains("more than 10 reachable states") &&
                        Catch::Contains("reached 11") && Catch::Contains("max_states") &&
                        Catch::Contains("|Q| = 16") && Catch::Contains("|S| = 16"));
  options.max_states = 0;
  CHECK_THROWS_AS(build_product(ls, b, options), ProductLimit);
}

TEST_CASE("build_product refuses a pair index beyond 2^32 keys") {
  // 100,000 states × 50,000 Büchi states = 5e9 pairs, keyed by q · 2^16 + s: refused before
  // anything is allocated.
  LetteredSystem ls;
  constexpr std::uint32_t n = 100'000;
  ls.graph.offsets.assign(n + 1, 0);
  ls.letter.assign(n, 0);
  ls.letters = {0};
  ls.initial = {0};
  Buchi b;
  for (int i = 0; i < 50'000; ++i) b.add_state();
  b.add_initial(S(0));
  CHECK_THROWS_WITH(build_product(ls, b),
                    Catch::Contains("pair index") && Catch::Contains("6553600000 keys") &&
                        Catch::Contains("5000000000 pairs") &&
                        Catch::Contains("|Q| = 100000") && Catch::Contains("|S| = 50000"));
}

TEST_CASE("build_product rejects malformed lettered systems with a message") {
  const Buchi b = coverage_automaton();
  const LetteredSystem good = lettered_system(grid(3, 3), b);
  LetteredSystem bad = good;
  bad.letter.pop_back();
  CHECK_THROWS_WITH(build_product(bad, b), Catch::Contains("letter has 8 entries for 9 states"));
  bad = good;
  bad.letter[4] = static_cast<std::uint32_t>(bad.letters.size());
  CHECK_THROWS_WITH(build_product(bad, b), Catch::Contains("state 4 has letter"));
  bad = good;
  bad.initial.push_back(9);
  CHECK_THROWS_WITH(build_product(bad, b), Catch::Contains("initial state 9"));
  bad = good;
  bad.graph.targets[0] = 12;
  CHECK_THROWS_WITH(build_product(bad, b), Catch::Contains("targets state 12"));
}

TEST_CASE("build_product of an automaton without initial states or a system without them") {
  const Buchi b = coverage_automaton();
  const LetteredSystem ls = lettered_system(grid(3, 3), b);
  const Product none = build_product(ls, Buchi({"a"}));
  CHECK(none.num_states() == 0);
  CHECK(none.initial.empty());
  LetteredSystem no_start = ls;
  no_start.initial.clear();
  const Product only_start = build_product(no_start, b);
  CHECK(only_start.num_states() == b.initial_states().size());
  CHECK(only_start.num_edges() == 0);
}
