// The names of the regions (names.hpp).

#include "names.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"

namespace tlmp::abstraction::detail {
namespace {

bool is_identifier(std::string_view name) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (name.empty() || !letter(name.front())) return false;
  return std::all_of(name.begin() + 1, name.end(), [&](char c) { return letter(c) || digit(c); });
}

/// Whether the LTL parser reads the name back as this very proposition (not as an operator,
/// a keyword, or run-together operators such as `GFa`); otherwise what it reads instead.
std::optional<std::string> misread_as_formula(std::string_view name) {
  const logic::ParseResult parsed = logic::parse_formula(name);
  const auto* formula = std::get_if<logic::Formula>(&parsed);
  if (formula == nullptr) return "an operator";
  if (formula->is(logic::Op::Ap) && formula->ap_name() == name) return std::nullopt;
  if (formula->is_constant()) return "the constant " + logic::to_string(*formula);
  // Prefix notation shows the run-together operators apart: "GFx" is "G F x".
  return quote_name(logic::to_string(*formula, logic::Syntax::Lbt));
}

}  // namespace

void check_region_names(const std::vector<Region>& regions, const Reporter& report) {
  std::map<std::string, std::size_t, std::less<>> seen;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const std::string path = region_path(i) + ".name";
    const std::string& name = regions[i].name;
    if (!is_identifier(name)) report.fail(path, quote_name(name) + " is not an identifier ([a-zA-Z_][a-zA-Z0-9_]*)");
    if (const auto misread = misread_as_formula(name))
      report.fail(path, quote_name(name) + " cannot name an atomic proposition: the LTL parser reads it as " + *misread);
    const auto [it, inserted] = seen.emplace(name, i);
    if (!inserted)
      report.fail(path, "duplicate region name " + quote_name(name) + " (also " + region_path(it->second) + ".name)");
  }
}

}  // namespace tlmp::abstraction::detail
