#include "planning_options.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common.hpp"

namespace tlmp::cli {

namespace {

/// One coordinate of --from: a finite number and nothing else.
double coordinate(const std::string& text, const std::string& whole) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || !std::isfinite(v)) {
    throw UsageError("--from '" + whole + "': expected X,Y (two finite numbers separated by a comma)");
  }
  return v;
}

}  // namespace

abstraction::Point parse_point(const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
    throw UsageError("--from '" + text + "': expected X,Y (two finite numbers separated by a comma)");
  }
  return {coordinate(text.substr(0, comma), text), coordinate(text.substr(comma + 1), text)};
}

std::string point_text(const abstraction::Point& x) {
  std::ostringstream out;
  out << '(' << x.x() << ", " << x.y() << ')';
  return out.str();
}

planning::CostModel cost_model(const std::string& name) {
  if (name == "hops") return planning::CostModel::Hops;
  if (name == "length") return planning::CostModel::Length;
  throw UsageError("--cost '" + name + "': unknown cost model (use hops or length)");
}

}  // namespace tlmp::cli
