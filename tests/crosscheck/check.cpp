// The checks of one formula: correct tools agree (the built-in against itself and against a
// generalised-Büchi tool); deliberately wrong tools are caught, named, and given a witness word
// on which their automaton disagrees with the semantics oracle; failures are reported per tool
// without stopping the other checks; witnesses are shortened.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "tlmp/automata/emptiness.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/crosscheck/check.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"

namespace {

using tlmp::crosscheck::check_formula;
using tlmp::crosscheck::CheckOptions;
using tlmp::crosscheck::FormulaCheck;
using tlmp::crosscheck::parse_tool;
using tlmp::crosscheck::ProblemKind;
using tlmp::crosscheck::Tool;
using tlmp::logic::Formula;
using tlmp::logic::parse_formula_or_throw;

const std::string kTools = TLMP_CROSSCHECK_TOOLS_DIR;
const std::string kTlmp = TLMP_BINARY;

std::string problems_text(const FormulaCheck& c) {
  std::string s;
  for (const auto& p : c.problems) s += p.message + "\n";
  return s;
}

/// The tools a check found wrong (failures excluded).
std::vector<std::string> wrong_tools(const FormulaCheck& c, const std::vector<Tool>& tools) {
  std::vector<std::string> names;
  for (const auto& p : c.problems) {
    if (p.kind == ProblemKind::ToolFailure) continue;
    for (std::size_t w : p.wrong) names.push_back(tools[c.translations[w].tool].name);
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

}  // namespace

TEST_CASE("check_formula: the built-in translator agrees with itself on random formulas",
          "[crosscheck][check][property]") {
  const std::vector<Tool> tools = {parse_tool("tlmp"), parse_tool("{ns}tlmp --no-simulation --no-simplify")};
  std::mt19937_64 rng(7);
  for (std::size_t i = 0; i < 60; ++i) {
    const Formula f = tlmp::logic::random_formula(rng, {"a", "b", "c"}, 10);
    const FormulaCheck c = check_formula(f, tools, CheckOptions{}, i);
    INFO(tlmp::logic::to_string(f) << "\n" << problems_text(c));
    REQUIRE(c.problems.empty());
    REQUIRE(c.translations.size() == 4);
    CHECK(c.translations[1].negated);
  }
}

TEST_CASE("check_formula: a generalised Büchi tool agrees", "[crosscheck][check]") {
  const std::vector<Tool> tools = {parse_tool("tlmp"), parse_tool("{gen}sh " + kTools + "/generalized.sh %f")};
  const FormulaCheck c = check_formula(parse_formula_or_throw("GF p0 & GF p1"), tools, CheckOptions{});
  INFO(problems_text(c));
  CHECK(c.problems.empty());
  CHECK(c.translations[2].stats->acceptance_sets == 2);
}

TEST_CASE("check_formula: wrong tools are named with a word that proves it", "[crosscheck][check]") {
  const std::vector<Tool> tools = {
      parse_tool("tlmp"),
      parse_tool("{drop}sh " + kTools + "/drop_edge.sh " + kTlmp + " %f"),
      parse_tool("{flip}sh " + kTools + "/flip_acceptance.sh " + kTlmp + " %f"),
  };
  for (const char* text : {"F a", "a U b", "G (a -> F b)", "GF a & F G b"}) {
    const Formula f = parse_formula_or_throw(text);
    const FormulaCheck c = check_formula(f, tools, CheckOptions{});
    INFO(text << "\n" << problems_text(c));
    CHECK(wrong_tools(c, tools) == std::vector<std::string>{"drop", "flip"});
    for (const auto& p : c.problems) {
      REQUIRE(p.witness);
      REQUIRE(p.wrong.size() == 1);
      const auto& t = c.translations[p.wrong.front()];
      CHECK(t.tool != 0);  // the built-in is never blamed
      // The witness is an independent proof: the automaton and the oracle disagree on it.
      CHECK(tlmp::automata::accepts(*t.run.automaton, *p.witness) !=
            tlmp::logic::evaluate(t.formula, *p.witness));
      CHECK(p.witness->prefix.size() + p.witness->cycle.size() <= 4);
    }
  }
}

TEST_CASE("check_formula: failures are per tool; the others are still checked", "[crosscheck][check]") {
  CheckOptions options;
  options.timeout = std::chrono::milliseconds(300);
  const std::vector<Tool> tools = {
      parse_tool("tlmp"), parse_tool("{garbage}sh " + kTools + "/garbage.sh"),
      parse_tool("{sleepy}sh " + kTools + "/sleepy.sh"), parse_tool("{fail}sh " + kTools + "/failing.sh %f"),
      parse_tool("{flip}sh " + kTools + "/flip_acceptance.sh " + kTlmp + " %f")};
  const FormulaCheck c = check_formula(parse_formula_or_throw("F a"), tools, options);
  INFO(problems_text(c));
  std::size_t failures = 0;
  for (const auto& p : c.problems) failures += p.kind == ProblemKind::ToolFailure ? 1 : 0;
  CHECK(failures == 6);  // three tools, φ and ¬φ
  CHECK(wrong_tools(c, tools) == std::vector<std::string>{"flip"});
  CHECK_THAT(problems_text(c), Catch::Contains("sleepy on φ: timed out after 300 ms"));
  CHECK_THAT(problems_text(c), Catch::Contains("fail on ¬φ: exit code 3; stderr: failing.sh: cannot translate !Fa"));
}

TEST_CASE("shorten_witness drops letters and propositions while the disagreement stays", "[crosscheck][check]") {
  // An automaton for F a that wrongly needs a b at some point: the short witness is a; ({}).
  const Formula fa = parse_formula_or_throw("F a");
  const auto wrong = tlmp::automata::translate(parse_formula_or_throw("F (a & b)"));
  auto w = tlmp::logic::parse_lasso_word_or_throw("c; b c; a c; (c; b)");
  REQUIRE(tlmp::crosscheck::disagrees(wrong, fa, w));
  const auto s = tlmp::crosscheck::shorten_witness(
      w, [&](const tlmp::logic::LassoWord& v) { return tlmp::crosscheck::disagrees(wrong, fa, v); });
  CHECK(tlmp::logic::to_string(s) == "a; ({})");
}
