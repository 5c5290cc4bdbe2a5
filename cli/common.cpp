#include "common.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <iostream>
#include <variant>

#include "tlmp/logic/parse.hpp"

namespace tlmp::cli {

namespace {

logic::Formula parse_or_usage_error(const std::string& text, const std::string& source,
                                    std::size_t line_offset) {
  auto result = logic::parse_formula(text);
  if (auto* error = std::get_if<logic::ParseError>(&result)) {
    logic::ParseError shifted = *error;
    shifted.line += line_offset;
    throw UsageError(shifted.to_string(source));
  }
  return std::get<logic::Formula>(result);
}

}  // namespace

logic::Formula read_specification(const std::string& formula) {
  logic::Formula f = read_formulas(formula, "").front().formula;
  if (f.uses_next()) {
    throw UsageError(formula + ": the continuous semantics (Sec. IV-B) has no next: X is not allowed");
  }
  return f;
}

std::vector<FormulaInput> read_formulas(const std::string& formula, const std::string& file) {
  if (formula.empty() == file.empty()) {
    throw UsageError(file.empty() ? "give a FORMULA or --file FILE"
                                  : "give either a FORMULA or --file FILE, not both");
  }
  std::vector<FormulaInput> inputs;
  if (file.empty()) {
    inputs.push_back({formula, formula, parse_or_usage_error(formula, formula, 0)});
    return inputs;
  }
  std::ifstream in(file);
  if (!in) throw UsageError(file + ": cannot open file");
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    // The error's line is relative to the text parsed (always 1 here): shift it to the file's.
    inputs.push_back({line, file + ":" + std::to_string(number),
                      parse_or_usage_error(line, file, number - 1)});
  }
  if (in.bad()) throw UsageError(file + ": read error");
  return inputs;
}

std::size_t whole_number(const std::string& option, const std::string& text, long long min,
                         long long max) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(begin, &end, 10);
  if (text.empty() || end != begin + text.size() || errno == ERANGE || v < min || v > max) {
    throw UsageError(option + " '" + text + "': expected a whole number from " + std::to_string(min) +
                     " to " + std::to_string(max));
  }
  return static_cast<std::size_t>(v);
}

std::uint64_t seed_number(const std::string& option, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(begin, &end, 10);
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text.front())) ||
      end != begin + text.size() || errno == ERANGE) {
    throw UsageError(option + " '" + text + "': expected a whole number from 0 to " +
                     std::to_string(std::numeric_limits<std::uint64_t>::max()));
  }
  return static_cast<std::uint64_t>(v);
}

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "∞" : "-∞";
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, 6).ptr;
  return std::string(buffer, end);
}

std::string wrapped(const std::string& text) {
  constexpr std::size_t kWidth = 79;
  std::string out, line;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = std::min(text.find(' ', begin), text.size());
    const std::string word = text.substr(begin, end - begin);
    if (!line.empty() && line.size() + 1 + word.size() > kWidth) {
      out += line + '\n';
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    begin = end + 1;
  }
  return out + line;
}

void print_json(const nlohmann::json& value) { std::cout << value.dump() << '\n'; }

CLI::Validator at_least_one() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos &&
            text.find_first_not_of('0') != std::string::npos) {
          return {};
        }
        return "expected a whole number >= 1, got '" + text + "'";
      },
      "N >= 1");
}

CLI::Validator whole_number_at_most(unsigned most) {
  return CLI::Validator(
      [most](std::string& text) -> std::string {
        if (!text.empty() && text.size() <= 10 &&
            text.find_first_not_of("0123456789") == std::string::npos &&
            std::stoull(text) <= most) {
          return {};
        }
        return "expected a whole number from 0 to " + std::to_string(most) + ", got '" + text + "'";
      },
      "0 <= N <= " + std::to_string(most));
}

}  // namespace tlmp::cli
