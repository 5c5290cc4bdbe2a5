// The messages of the world loader (messages.hpp).

#include "messages.hpp"

#include <array>
#include <charconv>

namespace tlmp::abstraction::detail {

std::string number_text(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string point_text(const Point& p) {
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) about "(" + std::string at -O2.
  std::string text = "(";
  text += number_text(p.x());
  text += ", ";
  text += number_text(p.y());
  text += ")";
  return text;
}

std::string quote_name(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (byte < 0x20 || byte >= 0x7f) {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string element_path(std::string_view path, std::size_t index) {
  return std::string(path) + "[" + std::to_string(index) + "]";
}

std::string region_path(std::size_t i) { return element_path("regions", i); }

void Reporter::fail(std::string_view path, std::string_view message) const {
  std::string text = source_ + ": ";
  if (!path.empty()) text += std::string(path) + ": ";
  throw WorldError(text + std::string(message));
}

}  // namespace tlmp::abstraction::detail
