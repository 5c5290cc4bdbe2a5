#pragma once
/// \file
/// Parsing LTL formulas in the spellings of Spot, LTL2BA and SPIN (README "Formula syntax").
///
/// Grammar, loosest to tightest binding:
///   f ::= f <-> f            (`<->`, `<=>`; right-associative)
///       | f -> f             (`->`, `=>`; right-associative)
///       | f | f              (`|`, `||`; n-ary)
///       | f & f              (`&`, `&&`; n-ary)
///       | f U f | f R f | f V f | f W f | f M f     (right-associative, one level)
///       | ! f | X f | F f | G f | <> f | [] f      (prefix, tightest)
///       | ( f ) | true | false | 1 | 0 | name | "quoted name"
/// Names are [a-zA-Z_][a-zA-Z0-9_]*, except that, as in Spot, a name cannot start with F, G or X
/// unless that letter is followed by a digit: `GFa` is G(F(a)), `F1` and `X0y` are names. After
/// an operand, a name cannot start with U, R, V, W or M either: `a Ub` is `a U b`. The single
/// letters U R V W M F G X are always operators; `true`, `false` are keywords. Any other name
/// (or one of these) can be written in double quotes: `"F1 area" U "true"`.
/// Quoted names may hold any character except a double quote and a newline.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

#include "tlmp/logic/formula.hpp"

namespace tlmp::logic {

/// A parse error as data: where (1-based line and column, counted in bytes) and what.
struct ParseError {
  std::size_t line = 1;
  std::size_t column = 1;
  std::string message;
  /// The input line the error is on, for display.
  std::string source_line;

  /// `SOURCE:LINE:COLUMN: MESSAGE`, then the source line, then a caret under the column.
  /// `source` names the input: a file name, or the formula itself on the command line.
  std::string to_string(std::string_view source) const;
  /// The offending input line followed by a line with a caret under the column.
  std::string caret_lines() const;
};

/// The error `message` at byte `offset` of `text`: its line, column and source line (without a
/// CRLF's carriage return). Shared by every parser of text input (formulas, words, automata).
ParseError parse_error_at(std::string_view text, std::size_t offset, std::string message);

struct ParseOptions {
  /// Deeper nesting (parentheses, prefix operators, right-nested binary operators) is an error
  /// at the position where the limit is crossed, rather than a stack overflow.
  unsigned max_depth = kMaxFormulaDepth;
};

/// Either the formula or the first error found.
using ParseResult = std::variant<Formula, ParseError>;

/// Parses `text` as one formula (surrounding white space allowed). Never throws for bad input;
/// allocation failure aside, every input gives a formula or an error.
ParseResult parse_formula(std::string_view text, const ParseOptions& options = {});

/// Thrown by `parse_formula_or_throw`.
class ParseFailure : public std::runtime_error {
 public:
  explicit ParseFailure(ParseError error);
  const ParseError& error() const { return error_; }

 private:
  ParseError error_;
};

/// Convenience form: the formula, or throws ParseFailure.
Formula parse_formula_or_throw(std::string_view text, const ParseOptions& options = {});

/// Shorthand for tests and examples: parse_formula_or_throw.
Formula operator""_ltl(const char* text, std::size_t length);

}  // namespace tlmp::logic
