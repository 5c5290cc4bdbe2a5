// The SVG chart writer: ticks, labels, CSV reading, and the figure's geometry (points inside
// the plot area, in x order, log axes placing decades evenly).
#include <catch2/catch.hpp>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "support/property.hpp"
#include "svg_plot.hpp"

namespace pt = tlmp::plot;

namespace {

/// The (cx, cy) of every marker circle, in document order.
std::vector<std::pair<double, double>> markers(const std::string& svg) {
  std::vector<std::pair<double, double>> points;
  const std::regex circle(R"re(<circle cx="([-0-9.]+)" cy="([-0-9.]+)")re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), circle); it != std::sregex_iterator(); ++it) {
    points.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  }
  return points;
}

}  // namespace

TEST_CASE("linear ticks are 1-2-5 steps covering the range") {
  tlmp::test::check_property("ticks lie in [lo, hi], evenly spaced, 2 to 11 of them", 300, [] {
    const double lo = *rc::gen::inRange(-100000, 100000) / 100.0;
    const double width = *rc::gen::inRange(1, 1000000) / 1000.0;
    const std::vector<double> t = pt::ticks(lo, lo + width, pt::Scale::Linear);
    RC_ASSERT(t.size() >= 2u);
    RC_ASSERT(t.size() <= 11u);
    const double step = t[1] - t[0];
    const double mantissa = step / std::pow(10, std::floor(std::log10(step) + 1e-12));
    RC_ASSERT((std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
               std::abs(mantissa - 5) < 1e-6 || std::abs(mantissa - 10) < 1e-6));
    for (std::size_t i = 0; i < t.size(); ++i) {
      RC_ASSERT(t[i] >= lo - step * 1e-6);
      RC_ASSERT(t[i] <= lo + width + step * 1e-6);
      if (i) RC_ASSERT(std::abs(t[i] - t[i - 1] - step) < step * 1e-6);
    }
  });
}

TEST_CASE("log ticks are the powers of ten, with 2 and 5 on short ranges") {
  CHECK(pt::ticks(1, 1e6, pt::Scale::Log) == std::vector<double>{1, 10, 100, 1e3, 1e4, 1e5, 1e6});
  CHECK(pt::ticks(1, 10, pt::Scale::Log) == std::vector<double>{1, 2, 5, 10});
  CHECK_THROWS_WITH(pt::ticks(0, 10, pt::Scale::Log), Catch::Contains("lo > 0"));
  CHECK(pt::tick_label(1e6, pt::Scale::Log) == "10^6");
  CHECK(pt::tick_label(100, pt::Scale::Log) == "100");
  CHECK(pt::tick_label(0.25, pt::Scale::Linear) == "0.25");
  CHECK(pt::tick_label(-3, pt::Scale::Linear) == "-3");
}

TEST_CASE("a chart places its points inside the plot area, log decades evenly") {
  pt::Chart chart;
  chart.title = "t <a&b>";
  chart.x_scale = chart.y_scale = pt::Scale::Log;
  chart.series = {{"s", {1000, 10, 100}, {1, 100, 10}}};
  const std::string svg = pt::to_svg(chart);
  CHECK_THAT(svg, Catch::Contains("t &lt;a&amp;b&gt;"));
  CHECK_THAT(svg, Catch::StartsWith("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  const auto m = markers(svg);
  REQUIRE(m.size() == 3);
  // Drawn in x order: 10, 100, 1000, with y 100, 10, 1 — equal pixel steps on log axes.
  CHECK(m[0].first < m[1].first);
  CHECK(m[1].first < m[2].first);
  CHECK(std::abs((m[1].first - m[0].first) - (m[2].first - m[1].first)) < 0.02);
  CHECK(std::abs((m[1].second - m[0].second) - (m[2].second - m[1].second)) < 0.02);
  CHECK(m[0].second < m[2].second);  // larger y is higher up (smaller pixel y)
  for (const auto& [px, py] : m) {
    CHECK(px >= 0);
    CHECK(px <= chart.width);
    CHECK(py >= 0);
    CHECK(py <= chart.height);
  }
}

TEST_CASE("charts reject what they cannot draw, naming the point") {
  pt::Chart chart;
  CHECK_THROWS_WITH(pt::to_svg(chart), Catch::Contains("no points"));
  chart.series = {{"a", {1, 2}, {1}}};
  CHECK_THROWS_WITH(pt::to_svg(chart), Catch::Contains("series 'a'"));
  chart.series = {{"b", {1, 2}, {1, 0}}};
  chart.y_scale = pt::Scale::Log;
  CHECK_THROWS_WITH(pt::to_svg(chart), Catch::Contains("series 'b' point 2") && Catch::Contains("log"));
  chart.series = {{"c", {1, NAN}, {1, 2}}};
  CHECK_THROWS_WITH(pt::to_svg(chart), Catch::Contains("not finite"));
}

TEST_CASE("CSV tables become one series per column and group") {
  const pt::Table t = pt::parse_csv("n,tool,ms\n1,tlmp,0.5\n2,tlmp,1\n1,\"spin, 6\",3\n2,\"spin, 6\",\n", "x.csv");
  REQUIRE(t.rows.size() == 4);
  CHECK(t.rows[2][1] == "spin, 6");
  const auto series = pt::series_from_table(t, "n", {"ms"}, "tool");
  REQUIRE(series.size() == 2);
  CHECK(series[0].name == "tlmp");
  CHECK(series[0].y == std::vector<double>{0.5, 1});
  CHECK(series[1].name == "spin, 6");
  CHECK(series[1].x == std::vector<double>{1});  // the empty cell is skipped
  CHECK_THROWS_WITH(pt::series_from_table(t, "m", {"ms"}), Catch::Contains("no column 'm'") && Catch::Contains("n, tool, ms"));
  CHECK_THROWS_WITH(pt::parse_csv("a,b\n1\n", "y.csv"), Catch::Contains("y.csv:2:"));
  CHECK_THROWS_WITH(pt::parse_csv("a,b\n\"1,2\n", "z.csv"), Catch::Contains("z.csv:2: unterminated"));
}
