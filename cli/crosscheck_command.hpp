#pragma once
#include <CLI/CLI.hpp>

namespace tlmp::cli {

/// Registers `tlmp crosscheck [FORMULA…] [--file FILE] [--random N [--seed S] [--size A..B]
/// [--aps K] [--no-next]] --tool CMD… [--timeout SECONDS] [--words N] [--jobs N] [--csv FILE]
/// [--json]`: ltlcross's cross-check of LTL translators (docs/crosscheck.md). Exit status 0
/// when every tool agrees with every other and with the semantics oracle, 1 on any
/// disagreement or tool failure, 2 on bad usage.
void register_crosscheck_command(CLI::App& app, int& status);

}  // namespace tlmp::cli
