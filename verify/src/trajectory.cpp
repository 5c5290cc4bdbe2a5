// Trajectory files (trajectory.hpp; docs/verify.md): `{"samples": [[t, x, y], …]}`, as written
// by `tlmp simulate --out` or by hand. The JSON syntax is checked with nlohmann's SAX interface,
// as the world files are (abstraction/src/world_json.cpp), so that a syntax error is reported at
// SOURCE:LINE:COLUMN and a field given twice is an error rather than silently overwritten.

#include "tlmp/core/json_dom.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tlmp/verify/trajectory.hpp"

namespace tlmp::verify {
namespace {

using Json = nlohmann::json;

std::string number_text(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

using core::json::described;
using core::json::element_path;
using core::json::type_name;

Json parse_json(std::string_view text, std::string_view source) {
  return core::json::parse_strict<TrajectoryError>(text, source);
}

/// Reads the samples of the checked document; `SOURCE: PATH: MESSAGE` for a wrong structure.
class SampleReader {
 public:
  explicit SampleReader(std::string_view source) : source_(source) {}

  TimedPath read(const Json& root) const {
    if (!root.is_object()) fail("", std::string("expected an object at the top level, got ") + type_name(root));
    if (!root.contains("samples")) fail("", "missing field \"samples\" (an array of [t, x, y])");
    const Json& samples = root["samples"];
    if (!samples.is_array()) fail("samples", "expected an array of samples [t, x, y], got " + described(samples));
    if (samples.empty()) fail("samples", "no samples (a trajectory needs at least one [t, x, y])");
    TimedPath path;
    path.points.reserve(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const std::string at = element_path("samples", i);
      TimedPoint p = read_sample(samples[i], at);
      if (!path.points.empty() && p.t < path.points.back().t)
        fail(at, "time " + number_text(p.t) + " is before the previous sample's " + number_text(path.points.back().t) +
                     " (times must not decrease)");
      path.points.push_back(std::move(p));
    }
    if (root.contains("cycle_from")) path.cycle_from = read_cycle_from(root["cycle_from"], path);
    return path;
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    std::string text = std::string(source_) + ": ";
    if (!path.empty()) text += path + ": ";
    throw TrajectoryError(text + message);
  }

  /// `cycle_from` (hybrid::Trajectory::cycle_from): a time in [first time, last time).
  double read_cycle_from(const Json& value, const TimedPath& path) const {
    if (!value.is_number()) fail("cycle_from", "expected a number (a time), got " + described(value));
    const double c = value.get<double>();
    if (!std::isfinite(c) || !(c >= path.points.front().t && c < path.points.back().t)) {
      fail("cycle_from", number_text(c) + " is not in [" + number_text(path.points.front().t) + ", " +
                             number_text(path.points.back().t) + "), the first and the last sample's times");
    }
    return c;
  }

  TimedPoint read_sample(const Json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 3)
      fail(path, "expected a sample [t, x, y] (an array of 3 numbers), got " + described(value));
    static constexpr std::array<const char*, 3> kNames = {"the time t", "x", "y"};
    std::array<double, 3> v{};
    for (std::size_t k = 0; k < 3; ++k) {
      const Json& element = value[k];
      // `simulate` writes a non-finite number as null: name it as such.
      if (element.is_null()) fail(path, std::string(kNames[k]) + " is null, not a finite number");
      if (!element.is_number()) fail(path, std::string(kNames[k]) + " is " + type_name(element) + ", not a number");
      v[k] = element.get<double>();
      if (!std::isfinite(v[k])) fail(path, std::string(kNames[k]) + " is not a finite number");
    }
    return TimedPoint{v[0], abstraction::Point(v[1], v[2])};
  }

  std::string_view source_;
};

}  // namespace

TimedPath parse_trajectory(std::string_view json_text, std::string_view source) {
  return SampleReader(source).read(parse_json(json_text, source));
}

TimedPath load_trajectory(const std::filesystem::path& file) {
  const std::string source = file.string();
  std::error_code ignored;
  if (!std::filesystem::exists(file, ignored)) throw TrajectoryError(source + ": no such file");
  if (std::filesystem::is_directory(file, ignored))
    throw TrajectoryError(source + ": is a directory, not a trajectory file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw TrajectoryError(source + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw TrajectoryError(source + ": cannot read the file");
  return parse_trajectory(text.str(), source);
}

TimedPath timed_path(const hybrid::Trajectory& trajectory) {
  TimedPath path;
  path.points.reserve(trajectory.samples.size());
  for (const hybrid::Sample& s : trajectory.samples) path.points.push_back(TimedPoint{s.t, s.x});
  path.cycle_from = trajectory.cycle_from;
  return path;
}

}  // namespace tlmp::verify
