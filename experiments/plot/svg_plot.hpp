#pragma once
/// \file
/// A small SVG line-chart writer for the experiments' figures: axes with ticks and
/// units, linear or logarithmic scales, one polyline with markers per series, a legend. And
/// the CSV reading that turns an experiment's CSV file into a chart.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tlmp::plot {

enum class Scale { Linear, Log };

struct Series {
  std::string name;
  std::vector<double> x, y;  ///< same length; points are drawn in x order
};

struct Chart {
  std::string title;
  std::string x_label, y_label;  ///< with units, e.g. "triangles", "time (ms)"
  Scale x_scale = Scale::Linear, y_scale = Scale::Linear;
  std::vector<Series> series;
  double width = 640, height = 420;
};

/// The chart as a standalone SVG document. Throws std::invalid_argument for no points, series
/// of unequal lengths, non-finite values, or a non-positive value on a log axis (naming the
/// series and the point).
std::string to_svg(const Chart& chart);

/// Tick values covering [lo, hi]: 1-2-5 steps (linear, about 4–8 ticks) or powers of ten (log;
/// with 2 and 5 between them when the range is under two decades). lo ≤ hi; for Log, lo > 0.
std::vector<double> ticks(double lo, double hi, Scale scale);

/// A tick label: integers plainly, others with few digits, powers of ten on log axes as 10^k.
std::string tick_label(double value, Scale scale);

/// A CSV table (RFC 4180 quoting, first line the header).
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// The index of a column; throws std::invalid_argument naming it and the columns there are.
  std::size_t column(std::string_view name) const;
};

/// Parses CSV text; throws std::invalid_argument as `SOURCE:LINE: …` for a row whose field
/// count differs from the header's or an unterminated quote.
Table parse_csv(std::string_view text, std::string_view source);

/// One series per (y column, distinct value of the group column) — named "y" or "group" or
/// "group: y" — with x from column x; rows whose x or y is empty or not a number are skipped.
/// Throws std::invalid_argument for an unknown column.
std::vector<Series> series_from_table(const Table& table, std::string_view x,
                                      const std::vector<std::string>& y,
                                      std::string_view group = {});

}  // namespace tlmp::plot
