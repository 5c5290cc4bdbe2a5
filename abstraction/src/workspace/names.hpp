#pragma once
// The names of the regions, which are the atomic propositions of the formulas (Sec. II). No
// CGAL here.

#include <vector>

#include "messages.hpp"
#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::abstraction::detail {

/// Refuses a region name that no formula can write (region_name_problem), and
/// duplicate names; the paths are those of the world file (`regions[i].name`).
void check_region_names(const std::vector<Region>& regions, const Reporter& report);

}  // namespace tlmp::abstraction::detail
