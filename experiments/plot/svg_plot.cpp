// The SVG line-chart writer: a plot area with a frame, grid lines at the ticks, tick labels,
// axis labels, one coloured polyline with round markers per series and a legend box.
#include "svg_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

namespace tlmp::plot {

namespace {

/// Colour-blind-safe palette (Okabe & Ito).
constexpr std::array<const char*, 8> kColours = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                 "#E69F00", "#56B4E9", "#F0E442", "#000000"};
constexpr double kMarginLeft = 72, kMarginRight = 16, kMarginTop = 36, kMarginBottom = 52;

std::string escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string fixed(double v, int digits = 2) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
};

void validate(const Chart& chart) {
  std::size_t points = 0;
  for (const Series& s : chart.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("series '" + s.name + "': " + std::to_string(s.x.size()) +
                                  " x values but " + std::to_string(s.y.size()) + " y values");
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const auto where = "series '" + s.name + "' point " + std::to_string(i + 1);
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        throw std::invalid_argument(where + " is not finite");
      }
      if ((chart.x_scale == Scale::Log && s.x[i] <= 0) || (chart.y_scale == Scale::Log && s.y[i] <= 0)) {
        throw std::invalid_argument(where + " is not positive, on a log axis");
      }
    }
    points += s.x.size();
  }
  if (points == 0) throw std::invalid_argument("the chart has no points");
}

/// The axis range: the data range widened to whole ticks (and made non-empty).
std::pair<double, double> axis_range(Range r, Scale scale) {
  if (scale == Scale::Log) {
    double lo = std::pow(10, std::floor(std::log10(r.lo)));
    double hi = std::pow(10, std::ceil(std::log10(r.hi)));
    if (lo == hi) lo /= 10, hi *= 10;
    return {lo, hi};
  }
  if (r.lo == r.hi) {
    const double pad = r.lo == 0 ? 1 : std::abs(r.lo) * 0.1;
    r.lo -= pad, r.hi += pad;
  }
  const std::vector<double> t = ticks(r.lo, r.hi, scale);
  const double step = t.size() > 1 ? t[1] - t[0] : 1;
  return {std::floor(r.lo / step + 1e-9) * step, std::ceil(r.hi / step - 1e-9) * step};
}

/// Maps data values to pixels along one axis.
struct Axis {
  double lo, hi, pixel_lo, pixel_hi;
  Scale scale;
  double operator()(double v) const {
    const double f = scale == Scale::Log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                                         : (v - lo) / (hi - lo);
    return pixel_lo + f * (pixel_hi - pixel_lo);
  }
};

void draw_axes(std::ostringstream& out, const Chart& c, const Axis& x, const Axis& y) {
  const double left = kMarginLeft, right = c.width - kMarginRight;
  const double top = kMarginTop, bottom = c.height - kMarginBottom;
  out << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << right - left
      << "\" height=\"" << bottom - top << "\" fill=\"none\" stroke=\"#333\"/>\n";
  for (double v : ticks(x.lo, x.hi, x.scale)) {
    const double px = x(v);
    out << "<line x1=\"" << fixed(px) << "\" y1=\"" << top << "\" x2=\"" << fixed(px) << "\" y2=\""
        << bottom << "\" stroke=\"#ddd\"/>\n";
    out << "<text x=\"" << fixed(px) << "\" y=\"" << bottom + 16
        << "\" text-anchor=\"middle\">" << escape(tick_label(v, x.scale)) << "</text>\n";
  }
  for (double v : ticks(y.lo, y.hi, y.scale)) {
    const double py = y(v);
    out << "<line x1=\"" << left << "\" y1=\"" << fixed(py) << "\" x2=\"" << right << "\" y2=\""
        << fixed(py) << "\" stroke=\"#ddd\"/>\n";
    out << "<text x=\"" << left - 6 << "\" y=\"" << fixed(py + 4)
        << "\" text-anchor=\"end\">" << escape(tick_label(v, y.scale)) << "</text>\n";
  }
  out << "<text x=\"" << (left + right) / 2 << "\" y=\"" << c.height - 12
      << "\" text-anchor=\"middle\">" << escape(c.x_label) << "</text>\n";
  out << "<text transform=\"translate(16," << (top + bottom) / 2
      << ") rotate(-90)\" text-anchor=\"middle\">" << escape(c.y_label) << "</text>\n";
  out << "<text x=\"" << (left + right) / 2 << "\" y=\"22\" text-anchor=\"middle\" "
      << "font-weight=\"bold\">" << escape(c.title) << "</text>\n";
}

void draw_series(std::ostringstream& out, const Series& s, const char* colour, const Axis& x,
                 const Axis& y) {
  std::vector<std::size_t> order(s.x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.x[a] < s.x[b]; });
  out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.8\" points=\"";
  for (std::size_t i : order) out << fixed(x(s.x[i])) << ',' << fixed(y(s.y[i])) << ' ';
  out << "\"/>\n";
  for (std::size_t i : order) {
    out << "<circle cx=\"" << fixed(x(s.x[i])) << "\" cy=\"" << fixed(y(s.y[i]))
        << "\" r=\"3\" fill=\"" << colour << "\"/>\n";
  }
}

void draw_legend(std::ostringstream& out, const Chart& c) {
  std::size_t longest = 0;
  for (const Series& s : c.series) longest = std::max(longest, s.name.size());
  const double w = 30 + 6.5 * static_cast<double>(longest), h = 16.0 * static_cast<double>(c.series.size()) + 8;
  const double x0 = kMarginLeft + 8, y0 = kMarginTop + 8;
  out << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << fixed(w) << "\" height=\""
      << fixed(h) << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n";
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    const double y = y0 + 14 + 16.0 * static_cast<double>(i);
    const char* colour = kColours[i % kColours.size()];
    out << "<line x1=\"" << x0 + 6 << "\" y1=\"" << y - 4 << "\" x2=\"" << x0 + 22 << "\" y2=\""
        << y - 4 << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>\n";
    out << "<text x=\"" << x0 + 26 << "\" y=\"" << y << "\">" << escape(c.series[i].name) << "</text>\n";
  }
}

std::vector<std::string> split_csv_line(std::string_view line, bool& unterminated) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        fields.back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.emplace_back();
    } else if (ch != '\r') {
      fields.back() += ch;
    }
  }
  unterminated = quoted;
  return fields;
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  std::size_t used = 0;
  try {
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace

std::vector<double> ticks(double lo, double hi, Scale scale) {
  if (!(lo <= hi)) throw std::invalid_argument("ticks: lo must not exceed hi");
  std::vector<double> t;
  if (scale == Scale::Log) {
    if (!(lo > 0)) throw std::invalid_argument("ticks: a log axis needs lo > 0");
    const int k0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
    const int k1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
    const bool fine = k1 - k0 < 2;
    for (int k = k0; k <= k1; ++k) {
      for (double m : fine ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
        const double v = m * std::pow(10, k);
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) t.push_back(v);
      }
    }
    return t;
  }
  const double range = hi > lo ? hi - lo : (lo == 0 ? 1 : std::abs(lo));
  const double raw = range / 5;
  const double magnitude = std::pow(10, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    t.push_back(std::abs(v) < step * 1e-9 ? 0 : v);
  }
  return t;
}

std::string tick_label(double value, Scale scale) {
  if (scale == Scale::Log) {
    const double k = std::log10(value);
    if (std::abs(k - std::round(k)) < 1e-9 && (k < -2 || k > 4)) {
      return "10^" + std::to_string(static_cast<int>(std::round(k)));
    }
  }
  std::ostringstream out;
  if (std::abs(value - std::round(value)) < 1e-9 * std::max(1.0, std::abs(value))) {
    out << static_cast<long long>(std::round(value));
  } else {
    out << std::setprecision(3) << value;
  }
  return out.str();
}

std::string to_svg(const Chart& c) {
  validate(c);
  Range xr, yr;
  for (const Series& s : c.series) {
    for (double v : s.x) xr.add(v);
    for (double v : s.y) yr.add(v);
  }
  const auto [xlo, xhi] = axis_range(xr, c.x_scale);
  const auto [ylo, yhi] = axis_range(yr, c.y_scale);
  const Axis x{xlo, xhi, kMarginLeft, c.width - kMarginRight, c.x_scale};
  const Axis y{ylo, yhi, c.height - kMarginBottom, kMarginTop, c.y_scale};
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << c.width << "\" height=\""
      << c.height << "\" viewBox=\"0 0 " << c.width << ' ' << c.height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  draw_axes(out, c, x, y);
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    draw_series(out, c.series[i], kColours[i % kColours.size()], x, y);
  }
  draw_legend(out, c);
  out << "</svg>\n";
  return out.str();
}

std::size_t Table::column(std::string_view name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it != header.end()) return static_cast<std::size_t>(it - header.begin());
  std::string known;
  for (const std::string& h : header) known += (known.empty() ? "" : ", ") + h;
  throw std::invalid_argument("no column '" + std::string(name) + "' (the columns are: " + known + ")");
}

Table parse_csv(std::string_view text, std::string_view source) {
  Table table;
  std::size_t line_number = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
    ++line_number;
    if (line.empty() || line == "\r") continue;
    bool unterminated = false;
    std::vector<std::string> fields = split_csv_line(line, unterminated);
    const std::string where = std::string(source) + ":" + std::to_string(line_number) + ": ";
    if (unterminated) throw std::invalid_argument(where + "unterminated quoted field");
    if (table.header.empty()) {
      table.header = std::move(fields);
    } else if (fields.size() != table.header.size()) {
      throw std::invalid_argument(where + std::to_string(fields.size()) + " fields, the header has " +
                                  std::to_string(table.header.size()));
    } else {
      table.rows.push_back(std::move(fields));
    }
  }
  if (table.header.empty()) throw std::invalid_argument(std::string(source) + ": no header line");
  return table;
}

std::vector<Series> series_from_table(const Table& table, std::string_view x,
                                      const std::vector<std::string>& y, std::string_view group) {
  const std::size_t xi = table.column(x);
  const std::optional<std::size_t> gi = group.empty() ? std::nullopt : std::optional(table.column(group));
  std::vector<Series> series;
  std::map<std::string, std::size_t> index;
  for (const std::string& column : y) {
    const std::size_t yi = table.column(column);
    for (const auto& row : table.rows) {
      const auto xv = number(row[xi]), yv = number(row[yi]);
      if (!xv || !yv) continue;
      std::string name = column;
      if (gi) name = y.size() == 1 ? row[*gi] : row[*gi] + ": " + column;
      auto [it, fresh] = index.emplace(name, series.size());
      if (fresh) series.push_back(Series{name, {}, {}});
      series[it->second].x.push_back(*xv);
      series[it->second].y.push_back(*yv);
    }
  }
  return series;
}

}  // namespace tlmp::plot
