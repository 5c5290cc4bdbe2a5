// The trajectory file TRAJ.json, both directions (trajectory_file.hpp; docs/hybrid.md
// "Trajectory files"). The writer works by hand, so that the bytes are fixed: numbers in the
// shortest form that reads back to the same double, strings escaped per RFC 8259. The reader
// uses the strict JSON reading of tlmp::json_dom, as the world files do
// (abstraction/src/world_json.cpp): a syntax error is reported at SOURCE:LINE:COLUMN and a
// field given twice is an error rather than silently overwritten.

#include "tlmp/hybrid/trajectory_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tlmp/core/json_dom.hpp"

namespace tlmp::hybrid {

namespace {

namespace pl = tlmp::planning;

class JsonWriter {
 public:
  JsonWriter& raw(std::string_view text) {
    out_ += text;
    return *this;
  }
  JsonWriter& number(double v) {
    if (!std::isfinite(v)) return raw("null");
    char buffer[64];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
    out_.append(buffer, end);
    return *this;
  }
  JsonWriter& integer(std::size_t v) { return raw(std::to_string(v)); }
  JsonWriter& boolean(bool v) { return raw(v ? "true" : "false"); }
  JsonWriter& string(std::string_view s) {
    out_ += '"';
    for (const char c : s) {
      switch (c) {
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        case '\n': out_ += "\\n"; break;
        case '\t': out_ += "\\t"; break;
        case '\r': out_ += "\\r"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char escape[8];
            std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned>(c));
            out_ += escape;
          } else {
            out_ += c;
          }
      }
    }
    out_ += '"';
    return *this;
  }
  JsonWriter& point(const Point& x) {
    raw("[").number(x.x()).raw(", ").number(x.y()).raw("]");
    return *this;
  }
  JsonWriter& key(std::string_view name) {
    string(name).raw(": ");
    return *this;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

void write_steps(JsonWriter& j, const std::vector<pl::PlanStep>& steps) {
  j.raw("[");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const pl::PlanStep& s = steps[i];
    j.raw(i ? ", " : "").raw("{").key("triangle").integer(s.triangle.value());
    j.raw(", ").key("buchi").integer(s.buchi.value()).raw(", ").key("point").point(s.point).raw("}");
  }
  j.raw("]");
}

}  // namespace

std::string trajectory_json(const ExecutionResult& result, const planning::Plan& plan,
                            std::string_view world, std::string_view formula) {
  const Trajectory& trajectory = result.trajectory;
  JsonWriter j;
  j.raw("{\n  ").key("world").string(world).raw(",\n  ").key("formula").string(formula);
  j.raw(",\n  ").key("accepted").boolean(result.accepted);
  j.raw(",\n  ").key("violated").boolean(result.violated);
  j.raw(",\n  ").key("stop_reason").string(result.stop_reason);
  j.raw(",\n  ").key("crossings").integer(result.crossings);
  j.raw(",\n  ").key("divergences").integer(result.divergences);
  j.raw(",\n  ").key("missed_transitions").integer(result.missed_transitions);
  j.raw(",\n  ").key("laps").integer(result.laps_completed);
  j.raw(",\n  ").key("plan").raw("{").key("halts").boolean(plan.halts).raw(", ").key("prefix");
  write_steps(j, plan.prefix);
  j.raw(", ").key("cycle");
  write_steps(j, plan.cycle);
  j.raw("}");

  j.raw(",\n  ").key("samples").raw("[");
  for (std::size_t i = 0; i < trajectory.samples.size(); ++i) {
    const Sample& s = trajectory.samples[i];
    j.raw(i ? ",\n    " : "\n    ").raw("[").number(s.t).raw(", ").number(s.x.x()).raw(", ");
    j.number(s.x.y()).raw("]");
  }
  j.raw("\n  ]");

  j.raw(",\n  ").key("transitions").raw("[");
  for (std::size_t i = 0; i < trajectory.transitions.size(); ++i) {
    const Transition& c = trajectory.transitions[i];
    j.raw(i ? ",\n    " : "\n    ").raw("{").key("t").number(c.t);
    j.raw(", ").key("from").integer(c.from.value()).raw(", ").key("to").integer(c.to.value());
    j.raw(", ").key("teleport").boolean(c.teleport).raw("}");
  }
  j.raw(trajectory.transitions.empty() ? "]" : "\n  ]");

  j.raw(",\n  ").key("teleports").raw("[");
  for (std::size_t i = 0; i < trajectory.teleports.size(); ++i) {
    const Teleport& jump = trajectory.teleports[i];
    j.raw(i ? ",\n    " : "\n    ").raw("{").key("t").number(jump.t);
    j.raw(", ").key("from").point(jump.from).raw(", ").key("to").point(jump.to).raw("}");
  }
  j.raw(trajectory.teleports.empty() ? "]" : "\n  ]");

  j.raw(",\n  ").key("replans").raw("[");
  for (std::size_t i = 0; i < trajectory.replans.size(); ++i) {
    const Replan& r = trajectory.replans[i];
    j.raw(i ? ",\n    " : "\n    ").raw("{").key("t").number(r.t);
    j.raw(", ").key("triangle").integer(r.triangle.value()).raw(", ").key("buchi").integer(r.buchi.value());
    j.raw(", ").key("reason").string(r.reason).raw("}");
  }
  j.raw(trajectory.replans.empty() ? "]" : "\n  ]");
  if (trajectory.cycle_from) j.raw(",\n  ").key("cycle_from").number(*trajectory.cycle_from);
  j.raw("\n}\n");
  return j.take();
}

namespace {

using Json = nlohmann::json;
using core::json::described;
using core::json::element_path;
using core::json::type_name;

std::string number_text(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

/// Reads the samples and cycle_from of the checked document; `SOURCE: PATH: MESSAGE` for a
/// wrong structure.
class TrajectoryReader {
 public:
  explicit TrajectoryReader(std::string_view source) : source_(source) {}

  Trajectory read(const Json& root) const {
    if (!root.is_object()) fail("", std::string("expected an object at the top level, got ") + type_name(root));
    if (!root.contains("samples")) fail("", "missing field \"samples\" (an array of [t, x, y])");
    const Json& samples = root["samples"];
    if (!samples.is_array()) fail("samples", "expected an array of samples [t, x, y], got " + described(samples));
    if (samples.empty()) fail("samples", "no samples (a trajectory needs at least one [t, x, y])");
    Trajectory trajectory;
    trajectory.samples.reserve(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const std::string at = element_path("samples", i);
      Sample s = read_sample(samples[i], at);
      if (!trajectory.samples.empty() && s.t < trajectory.samples.back().t)
        fail(at, "time " + number_text(s.t) + " is before the previous sample's " +
                     number_text(trajectory.samples.back().t) + " (times must not decrease)");
      trajectory.samples.push_back(s);
    }
    if (root.contains("cycle_from")) trajectory.cycle_from = read_cycle_from(root["cycle_from"], trajectory);
    return trajectory;
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    std::string text = std::string(source_) + ": ";
    if (!path.empty()) text += path + ": ";
    throw TrajectoryFileError(text + message);
  }

  /// `cycle_from` (Trajectory::cycle_from): a time in [first time, last time).
  double read_cycle_from(const Json& value, const Trajectory& trajectory) const {
    if (!value.is_number()) fail("cycle_from", "expected a number (a time), got " + described(value));
    const double c = value.get<double>();
    const double first = trajectory.samples.front().t;
    const double last = trajectory.samples.back().t;
    if (!std::isfinite(c) || !(c >= first && c < last)) {
      fail("cycle_from", number_text(c) + " is not in [" + number_text(first) + ", " + number_text(last) +
                             "), the first and the last sample's times");
    }
    return c;
  }

  Sample read_sample(const Json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 3)
      fail(path, "expected a sample [t, x, y] (an array of 3 numbers), got " + described(value));
    static constexpr std::array<const char*, 3> kNames = {"the time t", "x", "y"};
    std::array<double, 3> v{};
    for (std::size_t k = 0; k < 3; ++k) {
      const Json& element = value[k];
      // The writer writes a non-finite number as null: name it as such.
      if (element.is_null()) fail(path, std::string(kNames[k]) + " is null, not a finite number");
      if (!element.is_number()) fail(path, std::string(kNames[k]) + " is " + type_name(element) + ", not a number");
      v[k] = element.get<double>();
      if (!std::isfinite(v[k])) fail(path, std::string(kNames[k]) + " is not a finite number");
    }
    return Sample{v[0], Point(v[1], v[2])};
  }

  std::string_view source_;
};

}  // namespace

Trajectory read_trajectory_json(std::string_view text, std::string_view source) {
  return TrajectoryReader(source).read(core::json::parse_strict<TrajectoryFileError>(text, source));
}

Trajectory load_trajectory_file(const std::filesystem::path& file) {
  const std::string source = file.string();
  std::error_code ignored;
  if (!std::filesystem::exists(file, ignored)) throw TrajectoryFileError(source + ": no such file");
  if (std::filesystem::is_directory(file, ignored))
    throw TrajectoryFileError(source + ": is a directory, not a trajectory file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw TrajectoryFileError(source + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw TrajectoryFileError(source + ": cannot read the file");
  return read_trajectory_json(text.str(), source);
}

}  // namespace tlmp::hybrid
