#pragma once
#include <CLI/CLI.hpp>

namespace tlmp::cli {

/// Registers `tlmp plan WORLD FORMULA [--from X,Y] [--cost hops|length] [--beta B]
/// [--max-product-states N] [--max-cycle-work N] [--threads N] [--max-area A] [--max-edge L]
/// [--min-angle DEG] [--svg FILE] [--json]`: the optimal discrete plan of the paper's open-loop
/// controller (Sec. V, Algorithms 1–2) on the product of the world's FTS with the formula's
/// Büchi automaton, or the diagnosis of why none exists (exit status 1). The exit status is
/// written to `status`.
void register_plan_command(CLI::App& app, int& status);

}  // namespace tlmp::cli
