#pragma once
#include <CLI/CLI.hpp>

namespace tlmp::cli {

/// Registers `tlmp verify WORLD FORMULA TRAJ.json [--boundaries closed|entered]
/// [--resolution R] [--no-robustness] [--json]`: the continuous semantics (paper Sec. IV-B) of
/// the trajectory against the formula, evaluated on its exact observation signal, with the
/// earliest failing time and subformula of a violation and the spatial robustness degree.
/// Exit status 0 when satisfied, 1 when violated, 2 for bad input; written to `status`.
void register_verify_command(CLI::App& app, int& status);

}  // namespace tlmp::cli
