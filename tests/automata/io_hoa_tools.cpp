// The HOA reader on what LTL tools really print: generalised Büchi (Spot's default ltl2tgba
// output), aliases, implicit labels and streams of automata; and the emptiness check of
// generalised Büchi automata, against degeneralisation and the semantics oracle.
#include <catch2/catch.hpp>

#include <random>
#include <string>
#include <variant>
#include <vector>

#include "tlmp/automata/emptiness.hpp"
#include "tlmp/automata/io.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/semantics.hpp"

namespace {

using tlmp::automata::Buchi;
using tlmp::automata::Tgba;
using tlmp::logic::Formula;
using tlmp::logic::ParseError;

template <class T>
T expect_read(const std::variant<T, ParseError>& r, const std::string& text) {
  INFO("input:\n" << text);
  if (auto* e = std::get_if<ParseError>(&r)) FAIL(e->to_string("hoa"));
  return std::get<T>(r);
}

/// The automaton agrees with the formula on random lasso words over its propositions.
void require_language(const Buchi& a, Formula f, const std::vector<std::string>& aps,
                      unsigned seed) {
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 300; ++i) {
    const auto w = tlmp::logic::random_lasso_word(rng, aps, 3, 3);
    INFO("word " << tlmp::logic::to_string(w) << ", formula " << tlmp::logic::to_string(f));
    REQUIRE(tlmp::automata::accepts(a, w) == tlmp::logic::evaluate(f, w));
  }
}

// `ltl2tgba 'GFa & GFb'` (Spot 2.11): one state, two transition-based acceptance sets.
const std::string kSpotGfaGfb = R"(HOA: v1
name: "GFa & GFb"
States: 1
Start: 0
AP: 2 "a" "b"
acc-name: generalized-Buchi 2
Acceptance: 2 Inf(0)&Inf(1)
properties: trans-labels explicit-labels trans-acc complete
properties: deterministic stutter-invariant
--BODY--
State: 0
[!0&!1] 0
[0&!1] 0 {0}
[!0&1] 0 {1}
[0&1] 0 {0 1}
--END--
)";

}  // namespace

TEST_CASE("read_hoa: generalised Büchi, transition-based (ltl2tgba 'GFa & GFb')", "[io][hoa][spot]") {
  const Buchi a = expect_read(tlmp::automata::read_hoa(kSpotGfaGfb), kSpotGfaGfb);
  CHECK(a.name == "GFa & GFb");
  CHECK(a.num_accepting() >= 1);
  require_language(a, tlmp::logic::parse_formula_or_throw("GF a & GF b"), {"a", "b"}, 1);

  const Tgba g = expect_read(tlmp::automata::read_hoa_generalized(kSpotGfaGfb), kSpotGfaGfb);
  CHECK(g.num_sets() == 2);
  CHECK(g.num_states() == 1);
  CHECK(g.num_edges() == 4);
  CHECK_FALSE(tlmp::automata::is_empty(g));
}

TEST_CASE("read_hoa: generalised Büchi, state-based marks and parentheses", "[io][hoa]") {
  // G F a & G F !a with the sets on states, the condition in parentheses and out of order.
  const std::string text = R"(HOA: v1
States: 2
Start: 0
AP: 1 "a"
Acceptance: 3 (Inf(2) & (Inf(0)))
--BODY--
State: 0 {0}
[0] 0
[!0] 1
State: 1 {2}
[0] 0
[!0] 1
--END--
)";
  const Buchi a = expect_read(tlmp::automata::read_hoa(text), text);
  require_language(a, tlmp::logic::parse_formula_or_throw("GF a & GF !a"), {"a"}, 2);
  const Tgba g = expect_read(tlmp::automata::read_hoa_generalized(text), text);
  CHECK(g.num_sets() == 2);
}

TEST_CASE("read_hoa: aliases and implicit labels", "[io][hoa]") {
  // F(a & b) with aliases, one of them over another.
  const std::string aliased = R"(HOA: v1
States: 2
Start: 0
AP: 2 "a" "b"
Alias: @a 0
Alias: @ab @a & 1
Acceptance: 1 Inf(0)
--BODY--
State: 0
[!@ab] 0
[@ab] 1
State: 1 {0}
[t] 1
--END--
)";
  const Formula fab = tlmp::logic::parse_formula_or_throw("F (a & b)");
  require_language(expect_read(tlmp::automata::read_hoa(aliased), aliased), fab, {"a", "b"}, 3);

  // The same automaton with implicit labels: edge i of a state reads letter i (a = bit 0).
  const std::string implicit = R"(HOA: v1
States: 2
Start: 0
AP: 2 "a" "b"
Acceptance: 1 Inf(0)
properties: implicit-labels
--BODY--
State: 0
0 0 0 1
State: 1 {0}
1 1 1 1
--END--
)";
  const Buchi b = expect_read(tlmp::automata::read_hoa(implicit), implicit);
  CHECK(b.num_edges() == 8);
  require_language(b, fab, {"a", "b"}, 4);
}

TEST_CASE("read_hoa: all-accepting and none-accepting generalised readings", "[io][hoa]") {
  const std::string none = "HOA: v1\nStates: 1\nStart: 0\nAcceptance: 0 f\n--BODY--\nState: 0\n[t] 0\n--END--\n";
  CHECK(tlmp::automata::is_empty(expect_read(tlmp::automata::read_hoa_generalized(none), none)));
  CHECK_FALSE(tlmp::automata::find_accepting_lasso(expect_read(tlmp::automata::read_hoa(none), none)));
  const std::string all = "HOA: v1\nStates: 1\nStart: 0\nAcceptance: 0 t\n--BODY--\nState: 0\n[t] 0\n--END--\n";
  CHECK_FALSE(tlmp::automata::is_empty(expect_read(tlmp::automata::read_hoa_generalized(all), all)));
}

TEST_CASE("read_hoa_stream: several automata one after the other (ltl2tgba -F)", "[io][hoa]") {
  const std::string second = tlmp::automata::to_hoa(tlmp::automata::translate(
      tlmp::logic::parse_formula_or_throw("a U b")));
  const std::string text = kSpotGfaGfb + "\n/* between */\n" + second;
  auto all = expect_read(tlmp::automata::read_hoa_stream(text), text);
  REQUIRE(all.size() == 2);
  require_language(all[1], tlmp::logic::parse_formula_or_throw("a U b"), {"a", "b"}, 5);
  CHECK(expect_read(tlmp::automata::read_hoa_stream(""), "").empty());
  CHECK(expect_read(tlmp::automata::read_automata(text), text).size() == 2);
  // read_hoa reads one and says where the second begins.
  auto one = tlmp::automata::read_hoa(text);
  REQUIRE(std::holds_alternative<ParseError>(one));
  CHECK_THAT(std::get<ParseError>(one).message, Catch::Contains("read_hoa_stream"));
  // An error in the second automaton is placed in the whole stream.
  const std::string bad = kSpotGfaGfb + "HOA: v1\nAcceptance: 1 Fin(0)\n--BODY--\n--END--\n";
  auto r = tlmp::automata::read_hoa_stream(bad);
  REQUIRE(std::holds_alternative<ParseError>(r));
  CHECK(std::get<ParseError>(r).line == 18);  // the second automaton's Acceptance:
  CHECK_THAT(std::get<ParseError>(r).message, Catch::Contains("Fin"));
}

TEST_CASE("is_empty on generalised automata agrees with degeneralisation and the translator",
          "[emptiness][tgba][property]") {
  std::mt19937_64 rng(19);
  const std::vector<std::string> aps = {"a", "b", "c"};
  for (int i = 0; i < 300; ++i) {
    const Formula f = tlmp::logic::random_formula(rng, aps, 12);
    INFO("formula " << tlmp::logic::to_string(f));
    const Tgba g = tlmp::automata::translate_to_tgba(f);
    const Buchi d = tlmp::automata::degeneralize(g);
    const bool empty = tlmp::automata::is_empty(g);
    REQUIRE(empty == !tlmp::automata::find_accepting_lasso(d).has_value());
    REQUIRE(empty == !tlmp::automata::find_accepting_lasso(tlmp::automata::translate(f)).has_value());
    if (i % 10 == 0) require_language(d, f, aps, static_cast<unsigned>(i));
  }
}
