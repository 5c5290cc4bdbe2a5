#pragma once
// The messages of the world loader: numbers and names as the messages show them, and the
// Reporter that throws WorldError as `SOURCE: PATH: MESSAGE` (docs/worlds.md). No CGAL here.

#include <string>
#include <string_view>

#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::abstraction::detail {

/// The shortest decimal text that reads back as the same double.
std::string number_text(double value);

/// A point as `(x, y)`, each coordinate in its shortest round-trip form.
std::string point_text(const Point& p);

/// A name between double quotes, with bytes outside printable ASCII escaped, so that a message
/// always shows exactly which name was meant.
std::string quote_name(std::string_view text);

/// `PATH[INDEX]`, the field path of an array element.
std::string element_path(std::string_view path, std::size_t index);

/// The field path of region i: `regions[i]`.
std::string region_path(std::size_t i);

/// Throws WorldError as `SOURCE: PATH: MESSAGE` (docs/worlds.md).
class Reporter {
 public:
  explicit Reporter(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(std::string_view path, std::string_view message) const;

 private:
  std::string source_;
};

}  // namespace tlmp::abstraction::detail
