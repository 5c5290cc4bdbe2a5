// Region names as atomic propositions (world_names.hpp): the names a world may use, and the
// quoting hint for a formula in which the LTL parser read a region's name as operators.

#include "tlmp/abstraction/world_names.hpp"

#include <algorithm>
#include <unordered_map>
#include <variant>

#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"

namespace tlmp::abstraction {
namespace {

/// The formula the LTL parser reads from the bare name, when that is not the proposition
/// itself (`Goal` is G oal); nothing when the name reads back as itself or does not parse.
std::optional<logic::Formula> misread_formula(const std::string& name) {
  const logic::ParseResult parsed = logic::parse_formula(name);
  const auto* formula = std::get_if<logic::Formula>(&parsed);
  if (formula == nullptr) return std::nullopt;
  if (formula->is(logic::Op::Ap) && formula->ap_name() == name) return std::nullopt;
  return *formula;
}

bool has_proposition(logic::Formula f, const std::string& p) {
  const auto aps = f.aps();
  return std::any_of(aps.begin(), aps.end(), [&](logic::Formula ap) { return ap.ap_name() == p; });
}

/// phi with every occurrence of `from` replaced by `to` (memoised: formulas are shared DAGs).
logic::Formula substitute(logic::Formula phi, logic::Formula from, logic::Formula to,
                          std::unordered_map<logic::Formula, logic::Formula>& memo) {
  if (phi == from) return to;
  if (phi.num_children() == 0) return phi;
  if (const auto it = memo.find(phi); it != memo.end()) return it->second;
  std::vector<logic::Formula> children;
  children.reserve(phi.num_children());
  for (const logic::Formula c : phi.children()) children.push_back(substitute(c, from, to, memo));
  const logic::Formula out = logic::Formula::make(phi.op(), std::move(children));
  memo.emplace(phi, out);
  return out;
}

/// The hint for proposition p, when some region's name read bare yields it.
std::optional<std::string> quoting_hint(const std::vector<std::string>& region_names, logic::Formula phi,
                                        const std::string& p) {
  for (const std::string& region : region_names) {
    const std::optional<logic::Formula> misread = misread_formula(region);
    if (!misread || !has_proposition(*misread, p)) continue;
    const logic::Formula quoted = logic::Formula::ap(region);
    std::string hint = "the region " + logic::to_string(quoted) + " must be quoted in formulas";
    std::unordered_map<logic::Formula, logic::Formula> memo;
    const logic::Formula fixed = substitute(phi, *misread, quoted, memo);
    if (fixed != phi && has_proposition(fixed, region)) hint += ": " + logic::to_string(fixed);
    return hint;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> region_name_problem(std::string_view name) {
  if (name.empty()) return "the name is empty";
  if (name.find_first_of("\"\n") != std::string_view::npos)
    return "a formula cannot write a name holding '\"' or a newline (a quoted name ends there)";
  return std::nullopt;
}

std::vector<std::string> unknown_proposition_messages(const std::vector<std::string>& region_names,
                                                      logic::Formula phi, const std::string& world_label) {
  std::vector<std::string> messages;
  for (const logic::Formula ap : phi.aps()) {
    const std::string& p = ap.ap_name();
    if (std::find(region_names.begin(), region_names.end(), p) != region_names.end()) continue;
    std::string message = p + " is not a region of " + world_label + ": it is false everywhere";
    if (const auto hint = quoting_hint(region_names, phi, p)) message += "; " + *hint;
    messages.push_back(std::move(message));
  }
  return messages;
}

}  // namespace tlmp::abstraction
