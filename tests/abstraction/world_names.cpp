// Region names as atomic propositions: which names a world may use, and the messages for a
// formula's propositions that name no region, with the quoting hint for misread region names.

#include "tlmp/abstraction/world_names.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "tlmp/logic/parse.hpp"

namespace ab = tlmp::abstraction;
namespace lg = tlmp::logic;

namespace {

std::vector<std::string> messages(const std::vector<std::string>& regions, const std::string& formula) {
  return ab::unknown_proposition_messages(regions, lg::parse_formula_or_throw(formula), "w.json");
}

}  // namespace

TEST_CASE("region_name_problem: only names without a spelling in formulas are refused") {
  CHECK(ab::region_name_problem("") == "the name is empty");
  const std::string unquotable =
      "a formula cannot write a name holding '\"' or a newline (a quoted name ends there)";
  CHECK(ab::region_name_problem("a\"b") == unquotable);
  CHECK(ab::region_name_problem("a\nb") == unquotable);
  for (const char* ok : {"a", "Goal", "GFx", "true", "false", "my area", "1st", "x->y", "caf\xc3\xa9"}) {
    INFO(ok);
    CHECK_FALSE(ab::region_name_problem(ok));
  }
}

TEST_CASE("unknown_proposition_messages: one per proposition that is not a region") {
  CHECK(messages({"a", "b"}, "F a & G b").empty());
  CHECK(messages({"a"}, "F a & G c") == std::vector<std::string>{"c is not a region of w.json: it is false everywhere"});
  CHECK(messages({}, "F a & G c").size() == 2);
  // Quoted names are regions like any other.
  CHECK(messages({"Goal", "my area"}, "F \"Goal\" & G !\"my area\"").empty());
}

TEST_CASE("unknown_proposition_messages: a region name read unquoted gets the quoting hint") {
  const std::vector<std::string> regions = {"Goal", "Fridge", "a"};
  CHECK(messages(regions, "F Goal") ==
        std::vector<std::string>{
            "oal is not a region of w.json: it is false everywhere; the region \"Goal\" must be quoted in "
            "formulas: F\"Goal\""});
  // Fridge reads as F ridge; the corrected formula keeps the rest of the formula.
  CHECK(messages(regions, "G(a -> Fridge)") ==
        std::vector<std::string>{
            "ridge is not a region of w.json: it is false everywhere; the region \"Fridge\" must be quoted in "
            "formulas: G(a -> \"Fridge\")"});
  // Both misread at once: one message each, in the order of the formula's propositions.
  const std::vector<std::string> both = messages(regions, "F Goal & F Fridge");
  REQUIRE(both.size() == 2);
  for (const std::string& m : both) {
    INFO(m);
    CHECK(m.find("must be quoted in formulas") != std::string::npos);
  }
  // The proposition comes from a misread name but the misread subformula is not in the formula
  // (F oal, not G oal): the hint names the region without a corrected formula.
  CHECK(messages(regions, "F oal") ==
        std::vector<std::string>{
            "oal is not a region of w.json: it is false everywhere; the region \"Goal\" must be quoted in formulas"});
  // No region explains the proposition: no hint.
  CHECK(messages(regions, "F nowhere") ==
        std::vector<std::string>{"nowhere is not a region of w.json: it is false everywhere"});
}
