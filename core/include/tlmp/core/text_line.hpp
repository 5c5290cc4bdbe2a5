#pragma once
/// \file
/// Where a byte offset of a text lies, for error messages that name file:line:column: the
/// formula and automaton parsers, the word parser and the JSON readers all report through it.

#include <algorithm>
#include <cstddef>
#include <string_view>

namespace tlmp::core {

/// The line holding a byte offset: its 1-based number and its byte range [begin, end), without
/// the newline. The offset's 1-based column (in bytes) is offset − begin + 1.
struct TextLine {
  std::size_t line = 1;
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// The line of `offset` in `text` (an offset past the end is taken as the end).
inline TextLine line_at(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const std::string_view before = text.substr(0, offset);
  TextLine l;
  l.line = 1 + static_cast<std::size_t>(std::ranges::count(before, '\n'));
  const std::size_t newline = before.rfind('\n');
  l.begin = newline == std::string_view::npos ? 0 : newline + 1;
  const std::size_t end = text.find('\n', l.begin);
  l.end = end == std::string_view::npos ? text.size() : end;
  return l;
}

}  // namespace tlmp::core
