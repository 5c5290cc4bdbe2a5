#pragma once
// Shared by the tlmp subcommands: the error type that maps to exit status 2, formula input
// from the command line or a file, and JSON output.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "tlmp/logic/formula.hpp"

namespace tlmp::cli {

/// Exit statuses of the command-line contract (docs/cli.md).
enum ExitStatus : int { kSuccess = 0, kNegative = 1, kBadInput = 2 };

/// Bad usage or bad input: printed as `tlmp: error: <what>`, exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One formula with where it came from, for messages.
struct FormulaInput {
  std::string text;
  std::string source;  ///< the formula itself, or FILE:LINE
  logic::Formula formula;
};

/// Parses the formula given on the command line, or every non-empty line of FILE that is not a
/// `#` comment. A parse error throws UsageError with SOURCE:LINE:COLUMN and the caret lines.
std::vector<FormulaInput> read_formulas(const std::string& formula, const std::string& file);

/// The specification of a command on a world (plan, simulate, check-controllers, verify): one
/// formula of LTL without next, the paper's fragment. The continuous semantics (Sec. IV-B) has no
/// next — a trajectory has no "next instant" — and a discrete plan for X would not carry over to
/// the robot, so X is a UsageError.
logic::Formula read_specification(const std::string& formula);

/// CLI11 check for state limits (--max-states, --max-product-states): a whole number >= 1,
/// with a message a user can read (CLI::PositiveNumber prints the whole double range).
CLI::Validator at_least_one();

/// The most threads an option may ask for (--threads).
inline constexpr unsigned kMaxThreads = 1024;

/// CLI11 check for counts that may be 0 (--threads): a whole number from 0 to `most`.
CLI::Validator whole_number_at_most(unsigned most);

/// A whole number in [min, max] given to `option`, else UsageError naming the option and the
/// range (a sign, a fraction or trailing text is refused, not truncated).
std::size_t whole_number(const std::string& option, const std::string& text, long long min,
                         long long max);

/// A seed given to `option`: a whole number from 0 to 2^64 − 1 (a negative one is refused, not
/// wrapped).
std::uint64_t seed_number(const std::string& option, const std::string& text);

/// Six significant digits, ∞ for infinity: times and lengths in messages and summaries.
std::string number_text(double v);

/// A command's footer for its own --help: `text` wrapped at 79 columns.
std::string wrapped(const std::string& text);

/// Prints one JSON value on stdout, as `--json` promises.
void print_json(const nlohmann::json& value);

}  // namespace tlmp::cli
