// The --csv file of the experiment drivers (bench_translate, bench_triangulate, bench_plan,
// bench_hybrid): tidy data, one header line and one row per measurement, for experiments/run-all
// and plot. Cells are RFC 4180 text, numbers in plain decimal (a plotting script never meets an
// exponent or a locale), and an empty cell for a missing value.
#pragma once

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tlmp::bench {

/// A text cell: RFC 4180 quoting (the field in quotes, inner quotes doubled) when it holds a
/// comma, a quote or a line break, else the text as it is.
inline std::string csv_text(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

/// A number cell in plain decimal (no exponent), six significant digits, no trailing zeros and
/// no "-0"; an empty cell (a missing value) when the number is not finite.
inline std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  const int magnitude = v == 0 ? 0 : static_cast<int>(std::floor(std::log10(std::abs(v))));
  // Room for the largest double in %f (309 digits) and 15 decimals.
  std::array<char, 400> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.*f", std::clamp(5 - magnitude, 0, 15), v);
  std::string s = buffer.data();
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}

/// A count cell: the count in decimal, or an empty cell (a missing value) when there is none.
inline std::string csv_count(const std::optional<std::size_t>& v) { return v ? std::to_string(*v) : ""; }

/// The --csv file: the header line at construction, then rows, each flushed so that a run cut
/// short keeps the rows measured so far. A file that cannot be opened or written throws
/// std::runtime_error "FILE: cannot write the CSV file (reason)"; the drivers report it as
/// "<driver>: error: …" and exit with 2.
class CsvFile {
 public:
  /// Opens (truncates) `path` and writes the header line `columns`; every row must have as many
  /// cells. The cells are written as given: quote text cells with csv_text.
  CsvFile(const std::string& path, const std::vector<std::string>& columns)
      : path_(path), out_(path), width_(columns.size()) {
    if (!out_) throw std::runtime_error(path + ": cannot write the CSV file (" + std::strerror(errno) + ")");
    row(columns);
  }

  /// Writes one row of comma-separated cells and flushes it; a row of another width than the
  /// header is a bug of the driver (std::logic_error).
  void row(const std::vector<std::string>& cells) {
    if (cells.size() != width_) throw std::logic_error("a CSV row of the wrong width");
    for (std::size_t i = 0; i < cells.size(); ++i) out_ << (i == 0 ? "" : ",") << cells[i];
    out_ << '\n' << std::flush;
    if (!out_) throw std::runtime_error(path_ + ": cannot write the CSV file");
  }

 private:
  std::string path_;
  std::ofstream out_;
  std::size_t width_;
};

/// The --csv file when --csv FILE was given, opened before the runs so that a file that cannot
/// be written is reported at once (it throws as CsvFile does); nothing without --csv.
inline std::optional<CsvFile> open_csv(const std::optional<std::string>& path,
                                       const std::vector<std::string>& columns) {
  std::optional<CsvFile> csv;
  if (path) csv.emplace(*path, columns);
  return csv;
}

}  // namespace tlmp::bench
