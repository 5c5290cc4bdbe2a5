#pragma once
#include <CLI/CLI.hpp>

namespace tlmp::cli {

/// Registers `tlmp check-controllers WORLD [FORMULA] [--from X,Y] [--cost hops|length]
/// [--no-numerical] [--interior-points N] [--seed S] [--certificates] [--json]`: the
/// bisimulation certificate of the triangle controllers — of every (triangle, exit edge) pair
/// and every terminal controller of the world's triangulation, or only those the plan for
/// FORMULA uses — algebraic margins plus SUNDIALS confirmation, and observation preservation.
/// Exit status 0 when everything is certified, 1 when something fails (each failure listed),
/// 2 for bad input; written to `status`.
void register_check_controllers_command(CLI::App& app, int& status);

}  // namespace tlmp::cli
