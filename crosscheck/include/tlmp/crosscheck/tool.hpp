#pragma once
/// \file
/// LTL translators as tools, in ltlcross's convention: a command template with placeholders
/// for the formula and the output, or `tlmp` for the built-in translator (automata::translate).

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/formula.hpp"

namespace tlmp::crosscheck {

/// Where a tool writes its automaton.
enum class OutputKind {
  Stdout,  ///< no output placeholder: standard output, HOA or never claim detected
  Any,     ///< %O: a file, HOA or never claim detected
  Hoa,     ///< %H: a file in HOA
  Never,   ///< %N: a file holding a never claim
};

/// A translator. Templates use ltlcross's placeholders: %f (formula in Spot syntax), %s (SPIN),
/// %l (LBT prefix), %L (LTL2BA/LTL3BA), %F and %S (the formula written to a file, Spot and
/// SPIN syntax), %O, %H, %N (the output file, see OutputKind) and %% (a percent sign). The
/// formula and file names enter the command as single-quoted shell words, so no formula can
/// inject shell syntax.
struct Tool {
  std::string name;      ///< for tables: `{name}` of the spec, else the spec itself
  std::string command;   ///< the template (for the built-in: its option words)
  bool builtin = false;  ///< `tlmp [options]`: automata::translate in-process
  automata::TranslateOptions builtin_options;  ///< for the built-in
  OutputKind output = OutputKind::Stdout;
};

/// Parses a tool spec: `{name}` optionally prefixes a display name; `tlmp` alone or followed by
/// the built-in's options (`--no-simplify`, `--no-simulation`, `--max-states N`) is the built-in
/// translator, anything else a command template. Throws std::invalid_argument for an unknown
/// placeholder, several output placeholders, an empty template or a bad built-in option.
Tool parse_tool(std::string_view spec);

/// How a run of a tool ended (ltlcross's exit_status column).
enum class RunStatus { Ok, Timeout, ExitCode, Signal, NoOutput, ParseError, TooLarge };

/// ltlcross's names: ok, timeout, exit code, signal, no output, parse error, too large.
std::string_view to_string(RunStatus status);

/// The result of running a tool on one formula.
struct ToolRun {
  RunStatus status = RunStatus::Ok;
  std::optional<automata::Buchi> automaton;  ///< when status is Ok
  /// Acceptance sets of the automaton as the tool printed it (HOA `Acceptance: N`; 1 for never
  /// claims and the built-in translator).
  unsigned acceptance_sets = 1;
  std::optional<int> exit_code;
  /// What went wrong, with the tool's standard error (last lines) when there is one.
  std::string message;
  std::string command;  ///< the command line run (empty for the built-in)
  double seconds = 0;
};

/// Runs the tool on `f` with the given time-out (ignored by the built-in translator, which has
/// its own state limit). Temporary files live in a fresh directory under $TMPDIR (or /tmp),
/// removed afterwards. Never throws for a tool's failure: every failure is a status with a
/// message.
ToolRun run_tool(const Tool& tool, logic::Formula f, std::chrono::milliseconds timeout);

/// The command line a template gives for `f`, with %F, %S and the output placeholder naming
/// the files `directory`/formula.ltl, `directory`/formula.spin and `directory`/output.
std::string expand_template(const Tool& tool, logic::Formula f, const std::string& directory);

}  // namespace tlmp::crosscheck
