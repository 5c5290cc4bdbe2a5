// The command-line reading shared by the experiment drivers (example1, bench_hybrid, ompl_ltl):
// a bad option prints "PROGRAM: error: MESSAGE" and the usage on stderr and exits with status 2,
// as the tlmp command line does (docs/cli.md).
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <iostream>
#include <string>
#include <string_view>

namespace tlmp::experiments {

/// A driver's name and usage text, for its error messages.
struct Usage {
  std::string_view program;
  std::string_view text;
};

/// "PROGRAM: error: MESSAGE", the usage, exit status 2.
[[noreturn]] inline void usage_error(const Usage& usage, const std::string& message) {
  std::cerr << usage.program << ": error: " << message << '\n' << usage.text;
  std::exit(2);
}

/// A finite number given to `option`, and nothing else.
inline double number_option(const Usage& usage, std::string_view option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    usage_error(usage, std::string(option) + " '" + text + "': expected a number");
  }
  return v;
}

/// A whole number in [low, high] given to `option` (no sign, fraction or trailing text).
inline std::size_t count_option(const Usage& usage, std::string_view option, std::string_view text,
                                std::size_t low, std::size_t high) {
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < low || value > high) {
    usage_error(usage, std::string(option) + " '" + std::string(text) +
                           "': expected a whole number from " + std::to_string(low) + " to " +
                           std::to_string(high));
  }
  return value;
}

}  // namespace tlmp::experiments
