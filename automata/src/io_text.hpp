#pragma once
/// \file
/// Private to automaton I/O: positions in the input text and the internal error of the readers.

#include <cstddef>
#include <string>
#include <string_view>

#include "tlmp/logic/parse.hpp"

namespace tlmp::automata::detail {

/// Thrown inside a reader at the first error and turned into a ParseError at its entry point
/// (one exit for every error path, as in the logic parser).
struct ReadFailure {
  std::size_t offset;  ///< byte offset in the whole input
  std::string message;
};

/// [a-zA-Z_][a-zA-Z0-9_]*: a name SPIN, Promela and the LTL parser read without quotes.
bool is_identifier(std::string_view name);

/// Skips white space and `/* … */` comments from `pos`; nested comments when `nested` (HOA
/// allows `/*a/*b*/c*/`, C and Promela do not). Throws ReadFailure on an unterminated comment.
std::size_t skip_blanks(std::string_view text, std::size_t pos, bool nested);

/// `text` shown in a message: at most 40 bytes, in single quotes.
std::string quoted_excerpt(std::string_view text);

}  // namespace tlmp::automata::detail
