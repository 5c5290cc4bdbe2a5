// Automaton I/O (automata/include/tlmp/automata/io.hpp): golden HOA / never-claim / DOT
// outputs, writer → reader round trips on random automata, real outputs of Spot (embedded, in
// the exact shapes Spot 2.x prints) and of SPIN (run live) checked against the semantics
// oracle, and malformed inputs with their messages and positions.

#include "tlmp/automata/io.hpp"

#include <rapidcheck.h>
#include <rapidcheck/catch.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <variant>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/emptiness.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/semantics.hpp"

#include "support/property.hpp"

using namespace tlmp::automata;
using tlmp::logic::Formula;
using tlmp::logic::LassoWord;
using tlmp::logic::Op;
using tlmp::logic::ParseError;
using tlmp::logic::operator""_ltl;

namespace {

// ---------------------------------------------------------------- helpers

StateId sid(std::uint32_t i) {
  return StateId(i);
}

Buchi expect_automaton(const ReadResult& r, std::string_view source) {
  if (const auto* e = std::get_if<ParseError>(&r)) {
    FAIL("unexpected read error: " << e->to_string(source) << "\ninput:\n" << source);
  }
  return std::get<Buchi>(r);
}

Buchi hoa(std::string_view text) {
  return expect_automaton(read_hoa(text), text);
}
Buchi never(std::string_view text) {
  return expect_automaton(read_never_claim(text), text);
}

using tlmp::test::check_property;

/// An automaton as comparable data: edges as a set of (from, to, pos, neg).
struct Shape {
  std::vector<std::string> propositions;
  std::vector<bool> accepting;
  std::set<std::uint32_t> initial;
  std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint64_t, std::uint64_t>> edges;
  std::string name;
  bool operator==(const Shape&) const = default;
};

Shape shape_of(const Buchi& a) {
  Shape s;
  s.propositions = a.propositions();
  s.name = a.name;
  for (std::size_t q = 0; q < a.num_states(); ++q) {
    s.accepting.push_back(a.is_accepting(sid(static_cast<std::uint32_t>(q))));
    for (const Edge& e : a.out(sid(static_cast<std::uint32_t>(q)))) {
      s.edges.emplace(e.from.value(), e.to.value(), e.guard.pos, e.guard.neg);
    }
  }
  for (StateId q : a.initial_states()) s.initial.insert(q.value());
  return s;
}

/// The same, with guards as sets of named literals and states renumbered by `renumber` (the
/// never-claim reader numbers propositions by first appearance and states by written order).
using Literals = std::set<std::pair<std::string, bool>>;
struct NamedShape {
  std::vector<bool> accepting;
  std::set<std::uint32_t> initial;
  std::set<std::tuple<std::uint32_t, std::uint32_t, Literals>> edges;
  bool operator==(const NamedShape&) const = default;
};

Literals literals_of(const Buchi& a, Cube c) {
  Literals out;
  for (std::size_t i = 0; i < a.propositions().size(); ++i) {
    if (c.pos >> i & 1) out.emplace(a.propositions()[i], true);
    if (c.neg >> i & 1) out.emplace(a.propositions()[i], false);
  }
  return out;
}

/// `renumber` maps a's states into 0 … num_states - 1 (states it misses are non-accepting).
NamedShape named_shape(const Buchi& a, const std::vector<std::uint32_t>& renumber,
                       std::size_t num_states) {
  NamedShape s;
  s.accepting.resize(num_states);
  for (std::size_t q = 0; q < a.num_states(); ++q) {
    s.accepting[renumber[q]] = a.is_accepting(sid(static_cast<std::uint32_t>(q)));
    for (const Edge& e : a.out(sid(static_cast<std::uint32_t>(q)))) {
      s.edges.emplace(renumber[q], renumber[e.to.index()], literals_of(a, e.guard));
    }
  }
  for (StateId q : a.initial_states()) s.initial.insert(renumber[q.index()]);
  return s;
}

std::vector<std::uint32_t> identity(std::size_t n) {
  std::vector<std::uint32_t> v(n);
  std::iota(v.begin(), v.end(), 0u);
  return v;
}

/// `a` agrees with the oracle on `count` random lasso words over `props` (plus one proposition
/// the formula does not mention, which must not matter).
void check_language(const Buchi& a, Formula f, std::vector<std::string> props, std::uint64_t seed,
                    int count = 300) {
  props.push_back("unrelated");
  std::mt19937_64 rng(seed);
  for (int i = 0; i < count; ++i) {
    LassoWord w = tlmp::logic::random_lasso_word(rng, props, 3, 4);
    INFO("formula " << f << ", word " << tlmp::logic::to_string(w) << "\nautomaton:\n"
                    << to_hoa(a));
    REQUIRE(accepts(a, w) == tlmp::logic::evaluate(f, w));
  }
}

// ---------------------------------------------------------------- random automata

const std::vector<std::string> kPlainNames = {"p0", "p1", "p2", "p3", "p4"};
/// Names HOA can carry (any string); the first ones also fit a never claim.
const std::vector<std::string> kNeverNames = {"a", "Fire", "true", "area 1", "X",   "U",
                                              "1", "é",    "if",   "a->b",   "x;y", "p_0"};
const std::vector<std::string> kHoaOnlyNames = {"quote\"d",  "back\\slash", "",
                                                "new\nline", "[0]",         "t"};

std::vector<std::string> pick_names(const std::vector<std::string>& pool, std::size_t n) {
  std::vector<std::string> names = pool;
  std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
  std::shuffle(names.begin(), names.end(), rng);
  names.resize(std::min(n, names.size()));
  return names;
}

enum class Initial { Any, Single, NotSingle };

Buchi random_automaton(std::vector<std::string> names, Initial initial) {
  const auto num_states = *rc::gen::inRange<std::uint32_t>(initial == Initial::Single ? 1 : 0, 8);
  Buchi a(names);
  if (*rc::gen::inRange(0, 3) == 0) {
    a.name = *rc::gen::element(std::string("F a"), std::string("x */ y"), std::string("G \"b\""));
  }
  for (std::uint32_t q = 0; q < num_states; ++q) a.add_state(*rc::gen::arbitrary<bool>());
  for (std::uint32_t q = 0; q < num_states; ++q) {
    const int num_edges = *rc::gen::inRange(0, 5);
    for (int k = 0; k < num_edges; ++k) {
      Cube c;
      for (std::size_t i = 0; i < names.size(); ++i) {
        const int literal = *rc::gen::inRange(0, 3);
        if (literal == 1) c.pos |= std::uint64_t{1} << i;
        if (literal == 2) c.neg |= std::uint64_t{1} << i;
      }
      a.add_edge(sid(q), sid(*rc::gen::inRange<std::uint32_t>(0, num_states)), c);
    }
    // Now and then the state SPIN calls accept_all: accepting, one true self-loop.
    if (num_edges == 0 && *rc::gen::inRange(0, 4) == 0) {
      a.set_accepting(sid(q), true);
      a.add_edge(sid(q), sid(q), Cube::top());
    }
  }
  if (num_states > 0) {
    if (initial == Initial::Single) {
      a.add_initial(sid(*rc::gen::inRange<std::uint32_t>(0, num_states)));
    } else {
      for (std::uint32_t q = 0; q < num_states; ++q) {
        if (*rc::gen::inRange(0, 3) == 0) a.add_initial(sid(q));
      }
      if (initial == Initial::NotSingle && a.initial_states().size() == 1 && num_states > 1) {
        a.add_initial(sid((a.initial_states()[0].value() + 1) % num_states));
      }
    }
  }
  RC_PRE(initial != Initial::NotSingle || a.initial_states().size() != 1);
  return a;
}

// ---------------------------------------------------------------- fixtures

/// States 0 (initial) and 1 (accepting); 0 -a&!b-> 1, 0 -true-> 0, 1 -b-> 1.
Buchi sample_a() {
  Buchi a({"a", "b"});
  a.name = "F a";
  a.add_state(false);
  a.add_state(true);
  a.add_edge(sid(0), sid(1), Cube{0b01, 0b10});
  a.add_edge(sid(0), sid(0), Cube::top());
  a.add_edge(sid(1), sid(1), Cube{0b10, 0});
  a.add_initial(sid(0));
  return a;
}

/// Two initial states (0 accepting, 1 not) and an accepting sink 2 with a true self-loop.
Buchi sample_b() {
  Buchi b({"p"});
  b.add_state(true);
  b.add_state(false);
  b.add_state(true);
  b.add_edge(sid(0), sid(2), Cube{1, 0});
  b.add_edge(sid(1), sid(1), Cube{0, 1});
  b.add_edge(sid(1), sid(0), Cube{1, 0});
  b.add_edge(sid(2), sid(2), Cube::top());
  b.add_initial(sid(0));
  b.add_initial(sid(1));
  return b;
}

/// Deterministic: 0 (initial, accepting) -a-> 0, -!a-> 1; 1 has no edge.
Buchi sample_c() {
  Buchi c({"a"});
  c.add_state(true);
  c.add_state(false);
  c.add_edge(sid(0), sid(0), Cube{1, 0});
  c.add_edge(sid(0), sid(1), Cube{0, 1});
  c.add_initial(sid(0));
  return c;
}

}  // namespace

// ================================================================= golden outputs

TEST_CASE("to_hoa: golden outputs", "[io][hoa]") {
  CHECK(to_hoa(sample_a()) ==
        "HOA: v1\n"
        "name: \"F a\"\n"
        "States: 2\n"
        "Start: 0\n"
        "AP: 2 \"a\" \"b\"\n"
        "acc-name: Buchi\n"
        "Acceptance: 1 Inf(0)\n"
        "properties: trans-labels explicit-labels state-acc\n"
        "--BODY--\n"
        "State: 0\n"
        "[0&!1] 1\n"
        "[t] 0\n"
        "State: 1 {0}\n"
        "[1] 1\n"
        "--END--\n");
  CHECK(to_hoa(sample_b()) ==
        "HOA: v1\n"
        "States: 3\n"
        "Start: 0\n"
        "Start: 1\n"
        "AP: 1 \"p\"\n"
        "acc-name: Buchi\n"
        "Acceptance: 1 Inf(0)\n"
        "properties: trans-labels explicit-labels state-acc\n"
        "--BODY--\n"
        "State: 0 {0}\n"
        "[0] 2\n"
        "State: 1\n"
        "[!0] 1\n"
        "[0] 0\n"
        "State: 2 {0}\n"
        "[t] 2\n"
        "--END--\n");
  // Disjoint guards and one initial state: deterministic.
  CHECK(to_hoa(sample_c()) ==
        "HOA: v1\n"
        "States: 2\n"
        "Start: 0\n"
        "AP: 1 \"a\"\n"
        "acc-name: Buchi\n"
        "Acceptance: 1 Inf(0)\n"
        "properties: trans-labels explicit-labels state-acc deterministic\n"
        "--BODY--\n"
        "State: 0 {0}\n"
        "[0] 0\n"
        "[!0] 1\n"
        "State: 1\n"
        "--END--\n");
  CHECK(to_hoa(Buchi{}) ==
        "HOA: v1\n"
        "States: 0\n"
        "AP: 0\n"
        "acc-name: Buchi\n"
        "Acceptance: 1 Inf(0)\n"
        "properties: trans-labels explicit-labels state-acc deterministic\n"
        "--BODY--\n"
        "--END--\n");
  Buchi quoted({"say \"hi\"", "a\\b"});
  quoted.name = "\"q\"";
  CHECK(to_hoa(quoted).find("name: \"\\\"q\\\"\"\n") != std::string::npos);
  CHECK(to_hoa(quoted).find("AP: 2 \"say \\\"hi\\\"\" \"a\\\\b\"\n") != std::string::npos);
}

TEST_CASE("to_never_claim: golden outputs", "[io][never]") {
  CHECK(to_never_claim(sample_a()) ==
        "never { /* F a */\n"
        "T0_init:\n"
        "\tif\n"
        "\t:: (a && !b) -> goto accept_S1\n"
        "\t:: (1) -> goto T0_init\n"
        "\tfi;\n"
        "accept_S1:\n"
        "\tif\n"
        "\t:: (b) -> goto accept_S1\n"
        "\tfi;\n"
        "}\n");
  // Two initial states: a fresh T0_init with both first moves; the accepting sink, written
  // last, is `accept_all: skip`.
  CHECK(to_never_claim(sample_b()) ==
        "never {\n"
        "T0_init:\n"
        "\tif\n"
        "\t:: (p) -> goto accept_all\n"
        "\t:: (!p) -> goto T0_S1\n"
        "\t:: (p) -> goto accept_S0\n"
        "\tfi;\n"
        "accept_S0:\n"
        "\tif\n"
        "\t:: (p) -> goto accept_all\n"
        "\tfi;\n"
        "T0_S1:\n"
        "\tif\n"
        "\t:: (!p) -> goto T0_S1\n"
        "\t:: (p) -> goto accept_S0\n"
        "\tfi;\n"
        "accept_all:\n"
        "\tskip\n"
        "}\n");
  CHECK(to_never_claim(sample_c()) ==
        "never {\n"
        "accept_init:\n"
        "\tif\n"
        "\t:: (a) -> goto accept_init\n"
        "\t:: (!a) -> goto T0_S1\n"
        "\tfi;\n"
        "T0_S1:\n"
        "\tfalse;\n"
        "}\n");
  CHECK(to_never_claim(Buchi{}) == "never {\nT0_init:\n\tfalse;\n}\n");

  // An accept-everything state that is not last is written as a loop: SPIN would fall through
  // from `skip` into the next state's code.
  Buchi d({"p"});
  d.add_state(false);
  d.add_state(true);
  d.add_state(false);
  d.add_edge(sid(0), sid(1), Cube{1, 0});
  d.add_edge(sid(1), sid(1), Cube::top());
  d.add_edge(sid(0), sid(2), Cube{0, 1});
  d.add_initial(sid(0));
  CHECK(to_never_claim(d) ==
        "never {\n"
        "T0_init:\n"
        "\tif\n"
        "\t:: (p) -> goto accept_S1\n"
        "\t:: (!p) -> goto T0_S2\n"
        "\tfi;\n"
        "accept_S1:\n"
        "\tif\n"
        "\t:: (1) -> goto accept_S1\n"
        "\tfi;\n"
        "T0_S2:\n"
        "\tfalse;\n"
        "}\n");

  // Names the reader needs quoted; a comment that cannot close early.
  Buchi e({"Fire", "true", "area 1"});
  e.name = "x */ y";
  e.add_state(true);
  e.add_edge(sid(0), sid(0), Cube{0b001, 0b110});
  e.add_initial(sid(0));
  CHECK(to_never_claim(e) ==
        "never { /* x * / y */\n"
        "accept_init:\n"
        "\tif\n"
        "\t:: (Fire && !\"true\" && !\"area 1\") -> goto accept_init\n"
        "\tfi;\n"
        "}\n");
}

TEST_CASE("to_never_claim: unwritable propositions throw", "[io][never]") {
  for (const std::string& bad :
       {std::string("say \"hi\""), std::string("two\nlines"), std::string()}) {
    Buchi a({bad});
    a.add_state(true);
    a.add_initial(sid(0));
    CHECK_THROWS_AS(to_never_claim(a), std::invalid_argument);
  }
}

TEST_CASE("to_dot: golden output", "[io][dot]") {
  CHECK(to_dot(sample_a()) ==
        "digraph \"F a\" {\n"
        "  rankdir=LR;\n"
        "  node [shape=circle];\n"
        "  init0 [label=\"\", shape=none, width=0, height=0];\n"
        "  init0 -> 0;\n"
        "  0 [label=\"0\"];\n"
        "  1 [label=\"1\", shape=doublecircle];\n"
        "  0 -> 0 [label=\"true\"];\n"
        "  0 -> 1 [label=\"a & !b\"];\n"
        "  1 -> 1 [label=\"b\"];\n"
        "}\n");
  // Parallel guards merge into one edge; quotes in names and in the title are escaped.
  Buchi b({"area 1", "b"});
  b.name = "say \"x\"";
  b.add_state(false);
  b.add_edge(sid(0), sid(0), Cube{1, 0});
  b.add_edge(sid(0), sid(0), Cube{0, 2});
  CHECK(to_dot(b) ==
        "digraph \"say \\\"x\\\"\" {\n"
        "  rankdir=LR;\n"
        "  node [shape=circle];\n"
        "  0 [label=\"0\"];\n"
        "  0 -> 0 [label=\"\\\"area 1\\\" | !b\"];\n"
        "}\n");
}

// ================================================================= round trips

TEST_CASE("HOA round trip: read_hoa(to_hoa(a)) is a", "[io][hoa][property]") {
  check_property("plain names", 500, [] {
    Buchi a = random_automaton(pick_names(kPlainNames, *rc::gen::inRange<std::size_t>(0, 6)),
                               Initial::Any);
    const std::string text = to_hoa(a);
    auto read = read_hoa(text);
    RC_ASSERT(std::holds_alternative<Buchi>(read));
    RC_ASSERT(shape_of(std::get<Buchi>(read)) == shape_of(a));
    RC_ASSERT(to_hoa(std::get<Buchi>(read)) == text);
  });
  check_property("any names (quotes, backslashes, newlines, empty)", 500, [] {
    std::vector<std::string> pool = kNeverNames;
    pool.insert(pool.end(), kHoaOnlyNames.begin(), kHoaOnlyNames.end());
    Buchi a =
        random_automaton(pick_names(pool, *rc::gen::inRange<std::size_t>(0, 7)), Initial::Any);
    auto read = read_hoa(to_hoa(a));
    RC_ASSERT(std::holds_alternative<Buchi>(read));
    RC_ASSERT(shape_of(std::get<Buchi>(read)) == shape_of(a));
  });
}

TEST_CASE("never-claim round trip", "[io][never][property]") {
  check_property("one initial state: the same automaton, initial state first", 500, [] {
    Buchi a = random_automaton(pick_names(kNeverNames, *rc::gen::inRange<std::size_t>(0, 7)),
                               Initial::Single);
    const std::string text = to_never_claim(a);
    auto read = read_never_claim(text);
    if (const auto* e = std::get_if<ParseError>(&read))
      RC_FAIL(e->to_string("claim") + "\n" + text);
    const Buchi& b = std::get<Buchi>(read);
    // Written order: the initial state, then the others by index.
    const std::uint32_t init = a.initial_states()[0].value();
    std::vector<std::uint32_t> renumber(a.num_states());
    std::uint32_t next = 1;
    for (std::uint32_t q = 0; q < a.num_states(); ++q) renumber[q] = q == init ? 0 : next++;
    RC_ASSERT(b.num_states() == a.num_states());
    RC_ASSERT(named_shape(b, identity(b.num_states()), b.num_states()) ==
              named_shape(a, renumber, a.num_states()));
  });
  check_property(
      "zero or several initial states: a fresh initial state with their first moves", 500, [] {
        Buchi a = random_automaton(pick_names(kNeverNames, *rc::gen::inRange<std::size_t>(0, 7)),
                                   Initial::NotSingle);
        auto read = read_never_claim(to_never_claim(a));
        RC_ASSERT(std::holds_alternative<Buchi>(read));
        const Buchi& b = std::get<Buchi>(read);
        RC_ASSERT(b.num_states() == a.num_states() + 1);
        std::vector<std::uint32_t> shifted(a.num_states());
        std::iota(shifted.begin(), shifted.end(), 1u);
        NamedShape expected = named_shape(a, shifted, a.num_states() + 1);
        expected.initial = {0};
        for (StateId i : a.initial_states()) {
          for (const Edge& e : a.out(i))
            expected.edges.emplace(0, shifted[e.to.index()], literals_of(a, e.guard));
        }
        RC_ASSERT(named_shape(b, identity(b.num_states()), b.num_states()) == expected);
        // And the language is the same (the fresh state is visited once).
        std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
        std::vector<std::string> props = a.propositions();
        props.push_back("other");
        for (int k = 0; k < 5; ++k) {
          LassoWord w = tlmp::logic::random_lasso_word(rng, props, 2, 3);
          RC_ASSERT(accepts(a, w) == accepts(b, w));
        }
      });
}

// ================================================================= guards → cubes

namespace {

/// The HOA label of a boolean formula over p0…p3 (a printer independent of the one under test).
std::string hoa_label_of(Formula f) {
  switch (f.op()) {
    case Op::True:
      return "t";
    case Op::False:
      return "f";
    case Op::Ap:
      return f.ap_name().substr(1);
    case Op::Not:
      return "!(" + hoa_label_of(f.child(0)) + ")";
    case Op::And:
    case Op::Or: {
      std::string out = "(";
      for (std::size_t i = 0; i < f.num_children(); ++i) {
        if (i > 0) out += f.is(Op::And) ? " & " : " | ";
        out += hoa_label_of(f.child(i));
      }
      return out + ")";
    }
    case Op::Implies:
      return "(!(" + hoa_label_of(f.child(0)) + ") | " + hoa_label_of(f.child(1)) + ")";
    case Op::Equiv: {
      const std::string a = hoa_label_of(f.child(0));
      const std::string b = hoa_label_of(f.child(1));
      return "((" + a + " & " + b + ") | (!" + a + " & !" + b + "))";
    }
    default:
      throw std::logic_error("not boolean");
  }
}

Formula random_boolean(std::size_t max_size) {
  std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
  const auto size = *rc::gen::inRange<std::size_t>(1, max_size + 1);
  return tlmp::logic::random_formula(rng, {"p0", "p1", "p2", "p3"}, size,
                                     tlmp::logic::OperatorWeights::boolean());
}

/// The edges of state 0 (all its guards) match exactly the letters satisfying f, and the cubes
/// are a DNF without duplicates or absorbed cubes.
void check_guard_edges(const Buchi& b, Formula f) {
  auto edges = b.out(sid(0));
  for (std::size_t i = 0; i < edges.size(); ++i) {
    RC_ASSERT(edges[i].guard.satisfiable());
    for (std::size_t j = 0; j < edges.size(); ++j) {
      if (i != j) RC_ASSERT(!edges[i].guard.implies(edges[j].guard));
    }
  }
  const std::vector<std::string> names = {"p0", "p1", "p2", "p3"};
  for (unsigned v = 0; v < 16; ++v) {
    tlmp::logic::Letter letter;
    for (unsigned i = 0; i < 4; ++i) {
      if (v >> i & 1) letter.insert(names[i]);
    }
    const Valuation val = valuation_of(b, letter);
    const bool matched = std::any_of(edges.begin(), edges.end(),
                                     [&](const Edge& e) { return e.guard.matches(val); });
    RC_ASSERT(matched == tlmp::logic::evaluate(f, LassoWord{{}, {letter}}));
  }
}

}  // namespace

TEST_CASE("labels and guards become DNF cubes with the same meaning", "[io][guards][property]") {
  check_property("HOA labels", 500, [] {
    Formula f = random_boolean(20);
    const std::string text =
        "HOA: v1\nStates: 1\nStart: 0\nAP: 4 \"p0\" \"p1\" \"p2\" \"p3\"\n"
        "Acceptance: 0 t\n--BODY--\nState: 0\n[" +
        hoa_label_of(f) + "] 0\n--END--\n";
    auto read = read_hoa(text);
    if (const auto* e = std::get_if<ParseError>(&read))
      RC_FAIL(e->to_string("label") + "\n" + text);
    check_guard_edges(std::get<Buchi>(read), f);
  });
  check_property("never-claim guards (SPIN syntax)", 500, [] {
    Formula f = random_boolean(20);
    const std::string text = "never {\nT0_init:\n\tif\n\t:: (" +
                             tlmp::logic::to_string(f, tlmp::logic::Syntax::Spin) +
                             ") -> goto T0_init\n\tfi;\n}\n";
    auto read = read_never_claim(text);
    if (const auto* e = std::get_if<ParseError>(&read))
      RC_FAIL(e->to_string("guard") + "\n" + text);
    check_guard_edges(std::get<Buchi>(read), f);
  });
}

TEST_CASE("guards: absorption, constants, implication and equivalence", "[io][guards]") {
  Buchi b =
      hoa("HOA: v1 States: 1 Start: 0 AP: 3 \"a\" \"b\" \"c\" Acceptance: 0 t --BODY-- "
          "State: 0 [0 | 0&1 | !1&2] 0 [0&!0] 0 [f] 0 [t|0] 0 --END--");
  auto edges = b.out(sid(0));
  // [0 | 0&1 | !1&2]: 0&1 is absorbed by 0; [0&!0] and [f] give no edge; [t|0] is true.
  REQUIRE(edges.size() == 3);
  CHECK(edges[0].guard == Cube{0b001, 0});
  CHECK(edges[1].guard == Cube{0b100, 0b010});
  CHECK(edges[2].guard == Cube::top());

  Buchi n = never("never { T0_init: if :: ((p -> q) && (q <-> r)) -> goto T0_init fi; }");
  REQUIRE(n.propositions() == std::vector<std::string>{"p", "q", "r"});
  std::set<std::pair<std::uint64_t, std::uint64_t>> cubes;
  for (const Edge& e : n.out(sid(0))) cubes.emplace(e.guard.pos, e.guard.neg);
  // (!p | q) & (q & r | !q & !r) = !p&q&r | !p&!q&!r | q&r, and q&r absorbs !p&q&r.
  CHECK(cubes == std::set<std::pair<std::uint64_t, std::uint64_t>>{{0b110, 0}, {0, 0b111}});
}

// ================================================================= reading Spot's HOA

TEST_CASE("read_hoa: Spot's state-based Büchi output (ltl2tgba -B 'F a')", "[io][hoa][spot]") {
  const std::string text =
      "HOA: v1\nname: \"Fa\"\nStates: 2\nStart: 1\nAP: 1 \"a\"\nacc-name: Buchi\nAcceptance: 1 "
      "Inf(0)\n"
      "properties: trans-labels explicit-labels state-acc complete\n"
      "properties: deterministic stutter-invariant terminal\n--BODY--\nState: 0 {0}\n[t] 0\n"
      "State: 1\n[0] 0\n[!0] 1\n--END--";
  Buchi a = hoa(text);
  CHECK(a.name == "Fa");
  REQUIRE(a.propositions() == std::vector<std::string>{"a"});
  REQUIRE(a.num_states() == 2);
  CHECK(a.is_accepting(sid(0)));
  CHECK_FALSE(a.is_accepting(sid(1)));
  CHECK(a.initial_states() == std::vector<StateId>{sid(1)});
  REQUIRE(a.out(sid(0)).size() == 1);
  CHECK(a.out(sid(0))[0] == Edge{sid(0), sid(0), Cube::top(), 0});
  REQUIRE(a.out(sid(1)).size() == 2);
  CHECK(a.out(sid(1))[0] == Edge{sid(1), sid(0), Cube{1, 0}, 0});
  CHECK(a.out(sid(1))[1] == Edge{sid(1), sid(1), Cube{0, 1}, 0});
  check_language(a, "F a"_ltl, {"a"}, 1);
  // read_automaton dispatches on `HOA:`, also after blanks and comments.
  CHECK(shape_of(expect_automaton(read_automaton(" /* c */\n" + text), text)) == shape_of(a));
}

TEST_CASE("read_hoa: Spot's transition-based output is made state-based", "[io][hoa][spot]") {
  // ltl2tgba 'G F a' (a one-state TGBA with one acceptance set).
  const std::string gfa =
      "HOA: v1\nname: \"GFa\"\nStates: 1\nStart: 0\nAP: 1 \"a\"\nacc-name: Buchi\nAcceptance: 1 "
      "Inf(0)\n"
      "properties: trans-labels explicit-labels trans-acc complete\n"
      "properties: deterministic stutter-invariant\n--BODY--\nState: 0\n[0] 0 {0}\n[!0] "
      "0\n--END--\n";
  Buchi a = hoa(gfa);
  // State 0 is entered by the unmarked edge, its accepting copy 1 by the marked one.
  REQUIRE(a.num_states() == 2);
  CHECK_FALSE(a.is_accepting(sid(0)));
  CHECK(a.is_accepting(sid(1)));
  CHECK(a.initial_states() == std::vector<StateId>{sid(0)});
  Shape s = shape_of(a);
  CHECK(s.edges == decltype(s.edges){{0, 1, 1, 0}, {0, 0, 0, 1}, {1, 1, 1, 0}, {1, 0, 0, 1}});
  check_language(a, "G F a"_ltl, {"a"}, 2);

  // ltl2tgba 'G F a & G F b' -B would degeneralise; with one set on `a & b` edges only:
  // ltl2tgba 'G F (a & b)'.
  const std::string gfab =
      "HOA: v1\nname: \"GF(a & b)\"\nStates: 1\nStart: 0\nAP: 2 \"a\" \"b\"\nacc-name: Buchi\n"
      "Acceptance: 1 Inf(0)\nproperties: trans-labels explicit-labels trans-acc complete\n"
      "properties: deterministic stutter-invariant\n--BODY--\nState: 0\n[!0 | !1] 0\n[0&1] 0 "
      "{0}\n--END--\n";
  check_language(hoa(gfab), "G F (a & b)"_ltl, {"a", "b"}, 3);

  // The HOA specification's example of mixed state- and transition-based marks (aut7), for
  // GFa | G(b <-> Xa), with no `States:` header, and its transition-based twin (aut8).
  const std::string aut7 =
      "HOA: v1\nname: \"GFa | G(b <-> Xa)\"\nStart: 0\nacc-name: Buchi\nAcceptance: 1 Inf(0)\n"
      "AP: 2 \"a\" \"b\"\nproperties: explicit-labels trans-labels\n--BODY--\nState: 0\n [t] 1\n "
      "[1] 2\n"
      " [!1] 3\nState: 1 \"GFa\"\n [0] 1 {0}\n [!0] 1\nState: 2 \"a & G(b <-> Xa)\" {0}\n [0&1] 2\n"
      " [0&!1] 3\nState: 3 \"!a & G(b <-> Xa)\" {0}\n [!0&1] 2\n [!0&!1] 3\n--END--\n";
  const std::string aut8 =
      "HOA: v1\nname: \"GFa | G(b <-> Xa)\"\nStart: 0\nacc-name: Buchi\nAcceptance: 1 Inf(0)\n"
      "AP: 2 \"a\" \"b\"\nproperties: explicit-labels trans-labels trans-acc\n--BODY--\nState: 0\n "
      "[t] 1\n"
      " [1] 2\n [!1] 3\nState: 1 \"GFa\"\n [0] 1 {0}\n [!0] 1\nState: 2 \"a & G(b <-> Xa)\"\n "
      "[0&1] 2 {0}\n"
      " [0&!1] 3 {0}\nState: 3 \"!a & G(b <-> Xa)\"\n [!0&1] 2 {0}\n [!0&!1] 3 {0}\n--END--\n";
  const Formula f = "G F a | G(b <-> X a)"_ltl;
  Buchi b7 = hoa(aut7);
  CHECK(b7.num_states() == 4 + 3);  // copies of the targets of marked edges: 1, 2, 3
  check_language(b7, f, {"a", "b"}, 4);
  check_language(hoa(aut8), f, {"a", "b"}, 5);
}

TEST_CASE("read_hoa: all-accepting, state labels, comments, header order", "[io][hoa][spot]") {
  // ltl2tgba 'G a': acc-name: all.
  Buchi ga = hoa(
      "HOA: v1\nname: \"G a\"\nStates: 1\nStart: 0\nAP: 1 \"a\"\nacc-name: all\nAcceptance: 0 t\n"
      "properties: trans-labels explicit-labels state-acc deterministic\n"
      "properties: stutter-invariant very-weak\n--BODY--\nState: 0\n[0] 0\n--END--\n");
  CHECK(ga.is_accepting(sid(0)));
  check_language(ga, "G a"_ltl, {"a"}, 6);

  // The HOA specification's state-labelled GFa (aut5): two initial states, labels on states.
  Buchi gfa =
      hoa("HOA: v1\nname: \"GFa\"\nStates: 2\nStart: 0\nStart: 1\nacc-name: Buchi\nAcceptance: 1 "
          "Inf(0)\n"
          "AP: 1 \"a\"\n--BODY--\nState: [0] 0 {0}\n  0 1\nState: [!0] 1\n  0 1\n--END--\n");
  CHECK(gfa.initial_states() == std::vector<StateId>{sid(0), sid(1)});
  check_language(gfa, "G F a"_ltl, {"a"}, 7);

  // Everything on one line, nested comments, headers in another order, tool:, an unknown
  // lower-case header, v1.1 negated properties, a state name, Acceptance: 0 f.
  Buchi odd = hoa(
      "/* a /* nested */ comment */ HOA: v1.1 tool: \"spot\" \"2.11\" AP: 1 \"a\" Acceptance: 0 f "
      "Start: 0 properties: !complete x-custom: 1 \"two\" three States: 1 --BODY-- State: 0 "
      "\"zero\" [0] 0 /* end */ --END-- /* trailing */\n");
  CHECK(odd.num_states() == 1);
  CHECK_FALSE(odd.is_accepting(sid(0)));
  CHECK(odd.name.empty());
  CHECK(odd.num_edges() == 1);

  // No Start: no initial state; CRLF line ends.
  Buchi crlf =
      hoa("HOA: v1\r\nStates: 1\r\nAcceptance: 1 Inf(0)\r\n--BODY--\r\nState: 0 {0}\r\n[t] "
          "0\r\n--END--\r\n");
  CHECK(crlf.initial_states().empty());
  CHECK(crlf.is_accepting(sid(0)));
}

// ================================================================= reading never claims

TEST_CASE("read_never_claim: SPIN's shapes", "[io][never][spin]") {
  // spin -f '<>p': a `do` body and an atomic edge into the accepting sink accept_all.
  Buchi fp = never(
      "never  {    /* <>p */\nT0_init:\n\tdo\n\t:: atomic { ((p)) -> assert(!((p))) }\n"
      "\t:: (1) -> goto T0_init\n\tod;\naccept_all:\n\tskip\n}\n");
  CHECK(fp.name == "<>p");
  REQUIRE(fp.num_states() == 2);
  CHECK_FALSE(fp.is_accepting(sid(0)));
  CHECK(fp.is_accepting(sid(1)));
  CHECK(fp.initial_states() == std::vector<StateId>{sid(0)});
  CHECK(shape_of(fp).edges ==
        decltype(shape_of(fp).edges){{0, 1, 1, 0}, {0, 0, 0, 0}, {1, 1, 0, 0}});

  // spin -f '!(p U q)': stacked labels name one (accepting) state.
  Buchi npuq = never(
      "never  {    /* !(p U q) */\naccept_init:\nT0_init:\n\tdo\n\t:: (! ((q))) -> goto T0_init\n"
      "\t:: atomic { (! ((p)) && ! ((q))) -> assert(!(! ((p)) && ! ((q)))) "
      "}\n\tod;\naccept_all:\n\tskip\n}\n");
  REQUIRE(npuq.num_states() == 2);
  CHECK(npuq.is_accepting(sid(0)));
  CHECK(npuq.propositions() == std::vector<std::string>{"q", "p"});  // order of appearance
  check_language(npuq, "!(p U q)"_ltl, {"p", "q"}, 8);

  // spin -f 'false': the atomic edge's guard is false, so the sink is not reached.
  Buchi ff = never(
      "never  {    /* false */\naccept_init:\nT0_init:\n\tdo\n\t:: atomic { (false) -> "
      "assert(!(false)) }\n"
      "\tod;\naccept_all:\n\tskip\n}\n");
  CHECK(ff.out(sid(0)).empty());
  check_language(ff, "false"_ltl, {"p"}, 9);

  // An atomic edge without an accept_all state gets a fresh sink.
  Buchi fresh = never("never { T0_init: if :: atomic { (p) -> assert(!(p)) } fi; }");
  REQUIRE(fresh.num_states() == 2);
  CHECK(fresh.is_accepting(sid(1)));
  check_language(fresh, "p"_ltl, {"p"}, 10);
}

TEST_CASE("read_never_claim: options without a jump", "[io][never][spin]") {
  // spin -f '!(p0 U (<>(p2 -> <> p2) || [] p0))' (the formula is false): `do :: false od;`.
  const std::string unsat =
      "never  {    /* !(p0 U (<>(p2 -> <> p2) || [] p0)) */\nT0_init:\n\tdo\n\t:: "
      "false\n\tod;\n}\n";
  Buchi a = never(unsat);
  REQUIRE(a.num_states() == 1);
  CHECK(a.num_edges() == 0);
  check_language(a, "!(p0 U (F(p2 -> F p2) | G p0))"_ltl, {"p0", "p2"}, 13);
  // In `do … od` an option without a jump repeats the loop: a self-loop.
  Buchi loop = never("never { accept_init: do :: (p); :: (!p) -> goto T1 od; T1: false; }");
  REQUIRE(loop.out(sid(0)).size() == 2);
  CHECK(loop.out(sid(0))[0] == Edge{sid(0), sid(0), Cube{1, 0}, 0});
  CHECK(loop.out(sid(0))[1] == Edge{sid(0), sid(1), Cube{0, 1}, 0});
  check_language(loop, "G p"_ltl, {"p"}, 14);
  // In `if … fi` a false guard is never taken, so it cannot fall through.
  CHECK(never("never { T0_init: if :: (0) fi; }").num_edges() == 0);
}

TEST_CASE("read_never_claim: LTL2BA's shapes", "[io][never][ltl2ba]") {
  // ltl2ba -f 'G F p'
  Buchi gfp = never(
      "never { /* G F p */\nT0_init:\n\tif\n\t:: (1) -> goto T0_init\n\t:: (p) -> goto "
      "accept_S1\n\tfi;\n"
      "accept_S1:\n\tif\n\t:: (1) -> goto T0_init\n\t:: (p) -> goto accept_S1\n\tfi;\n}\n");
  CHECK(gfp.name == "G F p");
  check_language(gfp, "G F p"_ltl, {"p"}, 11);
  // ltl2ba -f 'F p'
  check_language(never("never { /* F p */\nT0_init:\n\tif\n\t:: (1) -> goto T0_init\n\t:: (p) -> "
                       "goto accept_all\n"
                       "\tfi;\naccept_all:\n\tskip\n}\n"),
                 "F p"_ltl, {"p"}, 12);
  // ltl2ba -f 'false', and `0` for a state without edges.
  CHECK(never("never { /* false */\nT0_init:\n\tfalse;\n}\n").num_edges() == 0);
  Buchi zero = never("never {\nT0_init:\n\tif\n\t:: (!p) -> goto T0_S1\n\tfi;\nT0_S1:\n\t0;\n}\n");
  CHECK(zero.out(sid(1)).empty());
  // T0_init first, then accept_init (the brief's stacked order), guards with && || ! true 0 1,
  // no semicolons, a `do` body, comments between states.
  Buchi stacked = never(
      "never { /* p U q */\nT0_init: /* first */\naccept_init:\n\tdo\n\t:: (p && !q || false) -> "
      "goto T0_init\n"
      "\t:: ((q) || 0) -> goto accept_all\n\t:: true -> goto T1_S2;\n\tod\n/* between "
      "*/\naccept_all:\n"
      "\tskip\nT1_S2: false\n}");
  CHECK(stacked.is_accepting(sid(0)));
  CHECK(stacked.out(sid(0)).size() == 3);
  CHECK(stacked.out(sid(2)).empty());
  // Names the LTL parser would read as operators are propositions here.
  Buchi names = never("never { T0_init: if :: (Fire && !X && GFa && U) -> goto T0_init fi; }");
  CHECK(names.propositions() == std::vector<std::string>{"Fire", "X", "GFa", "U"});
  CHECK(names.out(sid(0))[0].guard == Cube{0b1101, 0b0010});
}

// ================================================================= SPIN, live

namespace {

struct CommandResult {
  int status = -1;
  std::string output;
};

CommandResult run_command(const std::string& command) {
  CommandResult r;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), ::pclose);
  if (!pipe) return r;
  std::array<char, 4096> buffer{};
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe.get()))
    r.output.append(buffer.data(), n);
  const int status = ::pclose(pipe.release());
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace

TEST_CASE("read_never_claim: spin -f output agrees with the semantics oracle",
          "[io][never][spin]") {
  if (run_command("command -v spin >/dev/null 2>&1").status != 0) {
    FAIL(
        "SPIN is not installed (spin is not on PATH): this test reads live `spin -f` output; "
        "install it with scripts/install-deps (Debian package spin)");
  }
  const std::vector<std::string> formulas = {"<>p",
                                             "[]p",
                                             "[]<>p",
                                             "<>[]p",
                                             "!(p U q)",
                                             "p U q",
                                             "[](p -> <>q)",
                                             "p V q",
                                             "[]<>p && []<>q",
                                             "<>p && <>q",
                                             "<>(p && <>q)",
                                             "[](p || q) && <>r",
                                             "(p U q) U r",
                                             "[]<>p -> []<>q",
                                             "<>[]p || []<>q",
                                             "!(<>[]p)",
                                             "p && []!q",
                                             "true",
                                             "false",
                                             "[](p -> (q U r))",
                                             "(p <-> q) U r",
                                             "<>p -> [](q V p)",
                                             "!(p U (<>(r -> <> r) || [] p))"};
  std::uint64_t seed = 100;
  for (const std::string& text : formulas) {
    CommandResult r = run_command("timeout 10 spin -f '" + text + "' 2>&1");
    INFO("spin -f '" << text << "' printed:\n" << r.output);
    REQUIRE(r.status == 0);
    Buchi a = never(r.output);
    CHECK(a.name == text);  // SPIN puts the formula in the comment
    const Formula f = tlmp::logic::parse_formula_or_throw(text);
    check_language(a, f, {"p", "q", "r"}, ++seed);
    // Written back and read again, the claim keeps its language.
    check_language(never(to_never_claim(a)), f, {"p", "q", "r"}, seed);
  }
}

// ================================================================= malformed inputs

namespace {

struct Malformed {
  std::string text;
  std::string message;  ///< a part of the expected message
  std::size_t line;
  std::size_t column;
};

void check_malformed(const std::vector<Malformed>& cases, ReadResult (*reader)(std::string_view)) {
  for (const Malformed& m : cases) {
    INFO("input:\n" << m.text);
    ReadResult r = reader(m.text);
    REQUIRE(std::holds_alternative<ParseError>(r));
    const ParseError& e = std::get<ParseError>(r);
    INFO("error: " << e.to_string("input"));
    CHECK_THAT(e.message, Catch::Contains(m.message));
    CHECK(e.line == m.line);
    CHECK(e.column == m.column);
    // source_line is the line the error is on.
    std::size_t begin = 0;
    for (std::size_t l = 1; l < e.line; ++l) begin = m.text.find('\n', begin) + 1;
    std::string line = m.text.substr(begin, m.text.find('\n', begin) - begin);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    CHECK(e.source_line == line);
  }
}

/// A valid HOA text with `middle` as the header lines after `HOA: v1` and `body` as the body.
std::string hoa_with(const std::string& header, const std::string& body) {
  return "HOA: v1\n" + header + "--BODY--\n" + body + "--END--\n";
}
const std::string kHeader = "States: 2\nStart: 0\nAP: 2 \"a\" \"b\"\nAcceptance: 1 Inf(0)\n";

}  // namespace

TEST_CASE("read_hoa: malformed inputs", "[io][hoa][errors]") {
  std::vector<Malformed> cases = {
      {"", "expected 'HOA:' at the start", 1, 1},
      {"States: 1\n", "expected 'HOA:' at the start", 1, 1},
      {"HOA: v2\n", "unsupported HOA version 'v2'", 1, 6},
      {"HOA: v1\nStates: 2\nStart: 0&1\nAcceptance: 0 t\n--BODY--\n--END--\n", "alternating", 3, 9},
      {"HOA: v1\nAP: 1 \"a\"\nAlias: @a 0\nAlias: @a 0\n", "alias @a is defined twice", 4, 8},
      {"HOA: v1\nAlias: x\n", "expected an alias name", 2, 8},
      {hoa_with(kHeader, "State: 0\n[@a] 1\n"), "alias @a is not defined", 8, 2},
      {hoa_with(kHeader, "State: 0\n1\n[0] 1\n"), "mixes labelled and unlabelled", 9, 1},
      {hoa_with(kHeader, "State: 0\n[0] 1\n0\n"), "mixes labelled and unlabelled", 9, 1},
      {hoa_with(kHeader, "State: 0\n0 0 0 0 1\n"), "more implicitly labelled edges than the 4",
       8, 9},
      {"HOA: v1\nAcceptance: 2 Inf(0)|Inf(1)\n--BODY--\n--END--\n",
       "unsupported acceptance condition 'Inf(0)|Inf(1)': a disjunction", 2, 15},
      {"HOA: v1\nAcceptance: 2 Fin(0)&Inf(1)\nacc-name: Rabin 1\n--BODY--\n--END--\n",
       "(acc-name: Rabin 1)", 2, 15},
      {"HOA: v1\nAcceptance: 2 Inf(0)&Inf(2)\n--BODY--\n--END--\n",
       "acceptance set 2 is not declared", 2, 26},
      {"HOA: v1\nAcceptance: 1 Fin(0)\n--BODY--\n--END--\n",
       "unsupported acceptance condition 'Fin(0)'", 2, 15},
      {"HOA: v1\nAcceptance: 1 Inf(!0)\n--BODY--\n--END--\n", "unsupported acceptance condition", 2,
       15},
      {"HOA: v1\nAcceptance: 1 Inf(1)\n--BODY--\n--END--\n", "acceptance set 1 is not declared", 2,
       19},
      {"HOA: v1\nAcceptance: 1\n--BODY--\n--END--\n", "missing acceptance condition", 3, 1},
      {"HOA: v1\nStates: 1\n--BODY--\n--END--\n", "missing 'Acceptance:'", 3, 1},
      {hoa_with(kHeader, "State: 0\n[2] 1\n"),
       "atomic proposition 2 is not declared (AP: declares 2 propositions)", 8, 2},
      {hoa_with("States: 1\nAcceptance: 0 t\n", "State: 0\n[0] 0\n"),
       "atomic proposition 0 is not declared (AP: declares 0 propositions)", 6, 2},
      {hoa_with(kHeader, "State: 0\n[0] 5\n"), "state 5 is out of range (States: 2)", 8, 5},
      {hoa_with(kHeader, "State: 7\n"), "state 7 is out of range (States: 2)", 7, 8},
      {"HOA: v1\nStates: 2\nStart: 3\nAcceptance: 0 t\n--BODY--\n--END--\n",
       "state 3 is out of range", 3, 8},
      {hoa_with(kHeader, "State: 0\n[0] 1\n--ABORT--\n"), "aborted", 9, 1},
      {"HOA: v1\n--ABORT--\n", "aborted", 2, 1},
      {"HOA: v1\nAP: 2 \"a\"\nAcceptance: 0 t\n--BODY--\n--END--\n",
       "AP: declares 2 propositions but lists 1", 3, 1},
      {"HOA: v1\nAP: 1 \"a\" \"b\"\nAcceptance: 0 t\n--BODY--\n--END--\n", "but lists more", 2, 11},
      {"HOA: v1\nAP: 2 \"a\" \"a\"\nAcceptance: 0 t\n--BODY--\n--END--\n", "\"a\" is listed twice",
       2, 11},
      {"HOA: v1\nAP: 65\n", "at most 64", 2, 5},
      {"HOA: v1\nStates: 2000000\n", "more than tlmp reads (1000000 states)", 2, 9},
      {"HOA: v1\nStates: 3000000000\n", "too large", 2, 9},
      {hoa_with(kHeader, "State: 0\nState: 0\n"), "state 0 is defined twice", 8, 8},
      {hoa_with(kHeader, "State: 0 {1}\n"),
       "acceptance set 1 is not declared (Acceptance: declares 1 set)", 7, 11},
      {"HOA: v1\n" + kHeader + "--BODY--\nState: 0\n[0] 1\n", "missing '--END--'", 9, 1},
      {hoa_with(kHeader, "State: 0\n") + "HOA: v1\n", "text after '--END--'", 9, 1},
      {"HOA: v1 /* open\n", "unterminated comment", 1, 9},
      {"HOA: v1\nAP: 1 \"a\n", "unterminated string", 2, 7},
      {hoa_with(kHeader, "State: 0\n[0 & ] 1\n"), "expected a proposition number", 8, 6},
      {hoa_with(kHeader, "State: 0\n[0 1\n"), "expected '&', '|' or ']'", 8, 4},
      {hoa_with(kHeader, "State: 0\n[(0 | 1] 1\n"), "expected '&', '|' or ')'", 8, 8},
      {"HOA: v1\nFoo: 1\n", "unsupported header 'Foo:'", 2, 1},
      {"HOA: v1\nStates: 1\nStates: 1\n", "'States:' appears twice", 3, 1},
      {"HOA: v1\nHOA: v1\n", "may only appear once", 2, 1},
      {hoa_with(kHeader, "State: 0\n[0] 0&1\n"), "universal branching", 8, 6},
      {"HOA: v1\nStates: $\n", "unexpected '$'", 2, 9},
      {"HOA: v1\nStates: 1\n-x\n", "unexpected '-'", 3, 1},
      {hoa_with(kHeader, "[0] 1\n"), "edge before the first 'State:'", 7, 1},
      {hoa_with(kHeader, "State: [0] 0\n[1] 1\n"), "its state has one too", 8, 1},
      {"HOA: v1\nAcceptance: 0 t\n", "missing '--BODY--'", 3, 1},
      {"HOA: v1\nStates: x\n", "expected the number of states", 2, 9},
      {hoa_with(kHeader, "State: 0\n[0] 1 {x}\n"), "expected an acceptance set number", 8, 8},
      {hoa_with(kHeader, "Start: 1\n"), "expected 'State:' or '--END--'", 7, 1},
      // CRLF: the column counts bytes, the source line loses its CR.
      {"HOA: v1\r\nStates: 1\r\nAcceptance: 0 t\r\n--BODY--\r\nState: 0\r\n[1] 0\r\n--END--\r\n",
       "atomic proposition 1 is not declared", 6, 2},
  };
  REQUIRE(cases.size() >= 30);
  check_malformed(cases, read_hoa);
}

TEST_CASE("read_never_claim: malformed inputs", "[io][never][errors]") {
  std::vector<Malformed> cases = {
      {"", "expected 'never'", 1, 1},
      {"nevermore { }", "expected 'never'", 1, 1},
      {"never\n", "expected '{' after 'never'", 2, 1},
      {"never {\nT0_init:\n\tfalse;\n", "missing '}'", 4, 1},
      {"never { }", "at least one state", 1, 9},
      {"never {\nT0_init:\n\tif\n\t:: (p) goto T0_init\n\tfi;\n}\n", "expected '->' before 'goto'",
       4, 9},
      {"never {\nT0_init:\n\tif\n\t:: (p)\n\tfi;\n}\n", "falls through", 4, 5},
      {"never {\nT0_init:\n\tif\n\t:: atomic { (p) }\n\tfi;\n}\n", "expected '->' after the guard",
       4, 18},
      {"never {\nT0_init:\n\tif\n\t:: (p) -> goto nowhere\n\tfi;\n}\n",
       "'goto nowhere': no state has this label", 4, 17},
      {"never {\nT0_init:\n\tif\n\t:: (p &&) -> goto T0_init\n\tfi;\n}\n", "in a guard: ", 4, 10},
      {"never {\nT0_init:\n\tif\n\t:: (<>p) -> goto T0_init\n\tfi;\n}\n", "boolean formula", 4, 5},
      {"never {\nT0_init:\n\tif\n\t:: atomic { (p) -> assert(!(q)) }\n\tfi;\n}\n",
       "negation of its guard", 4, 28},
      {"never {\nT0_init:\n\tfalse;\nT0_init:\n\tfalse;\n}\n", "label 'T0_init' is defined twice",
       4, 1},
      {"never {\nT0_init:\n\twhile\n}\n", "expected 'if', 'do', 'skip' or 'false'", 3, 2},
      {"never {\nT0_init:\n\tfalse;\n}\nnever {\n", "text after the end of the never claim", 5, 1},
      {"never {\nT0_init:\n\tif\n\t:: else -> goto T0_init\n\tfi;\n}\n", "'else' guards", 4, 5},
      {"never {\nT0_init:\n\tif\n\t:: (p) -> T0_init\n\tfi;\n}\n", "expected 'goto'", 4, 12},
      {"never {\n\tif\n\t:: (p) -> goto T0_init\n\tfi;\n}\n", "expected a state label", 2, 2},
      {"never {\nT0_init:\n\tif\n\t(p) -> goto T0_init\n\tfi;\n}\n",
       "expected '::' (an option) or 'fi'", 4, 2},
      {"never {\nT0_init:\n\tdo\n\t:: (p) -> goto T0_init\n\tfi;\n}\n",
       "expected '::' (an option) or 'od'", 5, 2},
      {"never {\nT0_init:\n\tif\n\t:: (p)) -> goto T0_init\n\tfi;\n}\n", "unbalanced ')'", 4, 8},
      {"never {\nT0_init:\n\tif\n\t:: (\"p) -> goto T0_init\n\tfi;\n}\n",
       "unterminated quoted name", 4, 6},
      {"never {\nT0_init:\n\tif\n\t:: -> goto T0_init\n\tfi;\n}\n", "empty guard", 4, 5},
      {"never {\nT0_init:\n\tif\n\t:: atomic { (p) -> goto T0_init }\n\tfi;\n}\n",
       "expected 'assert'", 4, 21},
      {"never {\nT0_init:\n\tif\n\t:: atomic (p) -> assert(!(p))\n\tfi;\n}\n",
       "expected '{' after 'atomic'", 4, 12},
      {"never {\nT0_init:\n\tif\n\t:: atomic { (p) -> assert(!(p)) \n\tfi;\n}\n",
       "expected '}' to close 'atomic {'", 5, 2},
      {"never { /* open\nT0_init: false }", "unterminated comment", 1, 9},
      {"never {\nT0_init:\n\tif\n\t:: (p) -> goto\n\tfi;\n}\n", "expected a label after 'goto'", 5,
       2},
      {"never {\r\nT0_init:\r\n\tif\r\n\t:: (p |) -> goto T0_init\r\n\tfi;\r\n}\r\n",
       "in a guard: ", 4, 9},
  };
  REQUIRE(cases.size() >= 25);
  check_malformed(cases, read_never_claim);
}

TEST_CASE("more than 64 propositions is a clear error", "[io][errors]") {
  // HOA: at the count.
  std::string ap = "AP: 65";
  for (int i = 0; i < 65; ++i) ap += " \"p" + std::to_string(i) + "\"";
  auto r = read_hoa("HOA: v1\n" + ap + "\nAcceptance: 0 t\n--BODY--\n--END--\n");
  REQUIRE(std::holds_alternative<ParseError>(r));
  CHECK(std::get<ParseError>(r).message ==
        "AP: declares 65 atomic propositions; tlmp's guards hold at most 64");
  CHECK(std::get<ParseError>(r).line == 2);
  CHECK(std::get<ParseError>(r).column == 5);

  // 64 is fine.
  std::string ap64 = "AP: 64";
  for (int i = 0; i < 64; ++i) ap64 += " \"p" + std::to_string(i) + "\"";
  CHECK(hoa("HOA: v1\n" + ap64 + "\nAcceptance: 0 t\n--BODY--\n--END--\n").propositions().size() ==
        64);

  // Never claim: at the 65th name, wherever it appears.
  std::string guard;
  for (int i = 0; i < 64; ++i) guard += (i ? " && p" : "p") + std::to_string(i);
  const std::string claim =
      "never {\nT0_init:\n\tif\n\t:: (" + guard +
      ") -> goto T1\n\tfi;\nT1:\n\tif\n\t:: (p3 || extra) -> goto T1\n\tfi;\n}\n";
  auto n = read_never_claim(claim);
  REQUIRE(std::holds_alternative<ParseError>(n));
  CHECK(std::get<ParseError>(n).message ==
        "more than 64 atomic propositions (tlmp's guards hold at most 64)");
  CHECK(std::get<ParseError>(n).line == 8);
  CHECK(std::get<ParseError>(n).column == 12);
}

TEST_CASE("read_automaton dispatches on HOA:", "[io]") {
  CHECK(std::holds_alternative<Buchi>(read_automaton(to_hoa(sample_a()))));
  CHECK(std::holds_alternative<Buchi>(read_automaton(to_never_claim(sample_a()))));
  // A never-claim error comes from the never-claim reader, a HOA one from the HOA reader.
  auto bad_hoa = read_automaton("HOA: v1\n--BODY--\n");
  REQUIRE(std::holds_alternative<ParseError>(bad_hoa));
  CHECK_THAT(std::get<ParseError>(bad_hoa).message, Catch::Contains("Acceptance"));
  auto bad_never = read_automaton("States: 1\n");
  REQUIRE(std::holds_alternative<ParseError>(bad_never));
  CHECK_THAT(std::get<ParseError>(bad_never).message, Catch::Contains("never"));
}

TEST_CASE("deeply nested labels and guards give automata or errors, never exceptions",
          "[io][errors]") {
  auto hoa_label = [](const std::string& label) {
    return "HOA: v1\nAP: 2 \"a\" \"b\"\nAcceptance: 0 t\n--BODY--\nState: 0\n[" + label +
           "] 0\n--END--\n";
  };
  // 300 parentheses are allowed, 301 are not (the error is at the 301st).
  CHECK(hoa(hoa_label(std::string(300, '(') + "0" + std::string(300, ')'))).num_edges() == 1);
  auto deep = read_hoa(hoa_label(std::string(301, '(') + "0" + std::string(301, ')')));
  REQUIRE(std::holds_alternative<ParseError>(deep));
  CHECK(std::get<ParseError>(deep).message == "label nested more than 300 parentheses deep");
  CHECK(std::get<ParseError>(deep).line == 6);
  CHECK(std::get<ParseError>(deep).column == 302);
  // Three formula levels per parenthesis (| & !): 300 of them stay below kMaxFormulaDepth.
  std::string label = "0";
  for (int i = 0; i < 300; ++i) label = "!(0 | 1 & " + label + ")";
  CHECK_NOTHROW(read_hoa(hoa_label(label)));
  CHECK(std::holds_alternative<Buchi>(read_hoa(hoa_label(label))));
  CHECK_NOTHROW(read_hoa(hoa_label(std::string(100000, '!') + "0")));

  // A guard exactly kMaxFormulaDepth deep, p || (q && !(a && !(b && !(a && …)))), in an
  // atomic option: its negation would be one level too deep to build.
  std::string chain = "p";
  for (int i = 0; i < 499; ++i)
    chain = std::string("!(") + (i % 2 ? "a" : "b") + " && " + chain + ")";
  const std::string guard = "p || (q && " + chain + ")";
  REQUIRE(tlmp::logic::parse_formula_or_throw(guard).depth() == tlmp::logic::kMaxFormulaDepth);
  const std::string claim = "never { T0_init: if :: atomic { " + guard + " -> assert(!(p)) } fi; }";
  CHECK_NOTHROW(read_never_claim(claim));
  auto r = read_never_claim(claim);
  REQUIRE(std::holds_alternative<ParseError>(r));
  CHECK_THAT(std::get<ParseError>(r).message, Catch::Contains("negation of its guard"));
  CHECK(std::holds_alternative<Buchi>(
      read_never_claim("never { T0_init: if :: " + guard + " -> goto T0_init fi; }")));
}
