#pragma once
// Shared by `tlmp plan` and `tlmp simulate`: the --from point and the --cost model.

#include <string>

#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::cli {

/// "X,Y" as a point: two finite numbers separated by one comma, else UsageError naming --from.
abstraction::Point parse_point(const std::string& text);

/// "(x, y)" for messages.
std::string point_text(const abstraction::Point& x);

/// "hops" or "length", else UsageError naming --cost.
planning::CostModel cost_model(const std::string& name);

}  // namespace tlmp::cli
