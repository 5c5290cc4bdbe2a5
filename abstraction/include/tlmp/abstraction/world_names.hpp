#pragma once
/// \file
/// Region names as atomic propositions (paper Sec. II: each region of interest P_i is the set of
/// the proposition π_i): which names a world may give its regions, and the messages for
/// propositions of a formula that name no region, with the hint to quote a region name that the
/// LTL parser misread (`F Goal` reads as F G oal; the region is written `F "Goal"`).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tlmp/logic/formula.hpp"

namespace tlmp::abstraction {

/// Why `name` cannot name a region, or nothing when it can. Every non-empty name without a
/// double quote or a newline can: formulas write it bare when the LTL parser reads it back as
/// that proposition (`area1`), and double-quoted otherwise (`"Goal"`, `"my area"`, `"true"`),
/// as logic::to_string prints it. An empty name, or one holding `"` or a newline, has no
/// spelling in a formula (a quoted name ends at either).
std::optional<std::string> region_name_problem(std::string_view name);

/// One message per proposition of `phi` that is not among `region_names` (in the order of
/// phi.aps()), as `P is not a region of WORLD_LABEL: it is false everywhere`; when a region's
/// name, read unquoted by the LTL parser, contains that proposition (the region `Goal` read as
/// G oal gives `oal`), the message adds that the region must be quoted and, when the misread
/// subformula occurs in phi, the formula with the region quoted:
/// `oal is not a region of W: it is false everywhere; the region "Goal" must be quoted in
/// formulas: F "Goal"`. Empty when every proposition is a region.
std::vector<std::string> unknown_proposition_messages(const std::vector<std::string>& region_names,
                                                      logic::Formula phi, const std::string& world_label);

}  // namespace tlmp::abstraction
