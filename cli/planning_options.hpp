#pragma once
// Shared by `tlmp plan` and `tlmp simulate`: the --from point, the --cost model and the
// options and the limit error of the accepting-cycle searches.

#include <cstddef>
#include <string>

#include <CLI/CLI.hpp>

#include "common.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::cli {

/// "X,Y" as a point: two finite numbers separated by one comma, else UsageError naming --from.
abstraction::Point parse_point(const std::string& text);

/// "(x, y)" for messages.
std::string point_text(const abstraction::Point& x);

/// "hops" or "length", else UsageError naming --cost.
planning::CostModel cost_model(const std::string& name);

/// --max-cycle-work N and --threads N: planning::PlanOptions::max_cycle_work and ::threads.
void add_cycle_search_options(CLI::App& command, std::size_t& max_cycle_work, unsigned& threads);

/// The UsageError for a search that hit its limit: the library's message, with the option
/// that raises the limit.
UsageError search_limit_error(const automata::SearchLimit& e);

}  // namespace tlmp::cli
