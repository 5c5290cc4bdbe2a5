#pragma once
#include <CLI/CLI.hpp>

namespace tlmp::cli {

/// Registers `tlmp simulate WORLD FORMULA [--from X,Y] [--teleports K] [--seed S]
/// [--sample-dt DT [--slow-down]] [--laps N] [--cost hops|length] [--max-replans N]
/// [--max-cycle-work N] [--threads N] [--svg FILE] [--out TRAJ.json] [--json]`: the closed-loop
/// hybrid controller of the paper (Algorithm 3 with Remark 1) on the world's triangulation,
/// supervised at every crossing or every DT seconds, against the adversary of Definition 1 (K
/// random teleports). Exit status 0 when the run completes the task, 1 when it is violated, not
/// completed or unsatisfiable, 2 for bad input; written to `status`.
void register_simulate_command(CLI::App& app, int& status);

}  // namespace tlmp::cli
