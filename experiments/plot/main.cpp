// plot: an SVG line chart from a CSV file (docs/results.md's figures).
//
//   plot FILE.csv --x COL --y COL[,COL…] [--group COL] [--where COL=VALUE]… [--logx] [--logy]
//        [--title T] [--xlabel L] [--ylabel L] --out FILE.svg
//
// One series per y column and distinct value of the group column. Exit 2 with a message for
// bad options, unreadable files, unknown columns or values a log axis cannot show.
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "svg_plot.hpp"

namespace {

constexpr std::string_view kUsage = R"(usage: plot FILE.csv --x COL --y COL[,COL...] [options] --out FILE.svg
  --group COL        one series per distinct value of COL
  --where COL=VALUE  keep only rows where COL is VALUE (repeatable)
  --logx, --logy     logarithmic axes
  --title T, --xlabel L, --ylabel L
)";

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, sep);) parts.push_back(part);
  return parts;
}

int run(int argc, char** argv) {
  std::string csv, x, group, out;
  std::vector<std::string> y;
  std::vector<std::pair<std::string, std::string>> where;
  tlmp::plot::Chart chart;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(arg) + " needs a value");
      return argv[++i];
    };
    if (arg == "--x") x = value();
    else if (arg == "--y") y = split(value(), ',');
    else if (arg == "--group") group = value();
    else if (arg == "--where") {
      const std::string w = value();
      const auto eq = w.find('=');
      if (eq == std::string::npos) throw std::invalid_argument("--where '" + w + "': expected COL=VALUE");
      where.emplace_back(w.substr(0, eq), w.substr(eq + 1));
    } else if (arg == "--logx") chart.x_scale = tlmp::plot::Scale::Log;
    else if (arg == "--logy") chart.y_scale = tlmp::plot::Scale::Log;
    else if (arg == "--title") chart.title = value();
    else if (arg == "--xlabel") chart.x_label = value();
    else if (arg == "--ylabel") chart.y_label = value();
    else if (arg == "--out") out = value();
    else if (arg == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (!arg.empty() && arg[0] != '-' && csv.empty()) csv = arg;
    else throw std::invalid_argument("unknown argument '" + std::string(arg) + "'");
  }
  if (csv.empty() || x.empty() || y.empty() || out.empty()) {
    throw std::invalid_argument("FILE.csv, --x, --y and --out are required");
  }
  std::ifstream in(csv);
  if (!in) throw std::invalid_argument("cannot read '" + csv + "'");
  std::stringstream text;
  text << in.rdbuf();
  tlmp::plot::Table table = tlmp::plot::parse_csv(text.str(), csv);
  for (const auto& [column, wanted] : where) {
    const std::size_t c = table.column(column);
    std::erase_if(table.rows, [&](const std::vector<std::string>& row) { return row[c] != wanted; });
  }
  chart.series = tlmp::plot::series_from_table(table, x, y, group);
  if (chart.x_label.empty()) chart.x_label = x;
  const std::string svg = tlmp::plot::to_svg(chart);
  std::ofstream file(out);
  if (!(file << svg)) throw std::invalid_argument("cannot write '" + out + "'");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "plot: error: " << e.what() << "\n";
    return 2;
  }
}
