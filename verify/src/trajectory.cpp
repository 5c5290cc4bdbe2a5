// Trajectory files (trajectory.hpp; docs/verify.md): `{"samples": [[t, x, y], …]}`, as written
// by `tlmp simulate --out` or by hand. The JSON syntax is checked with nlohmann's SAX interface,
// as the world files are (abstraction/src/world_json.cpp), so that a syntax error is reported at
// SOURCE:LINE:COLUMN and a field given twice is an error rather than silently overwritten.

#include <nlohmann/json.hpp>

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

std::string element_path(std::string_view path, std::size_t index) {
  return std::string(path) + "[" + std::to_string(index) + "]";
}

/// 1-based line and column (in bytes) of a byte offset.
std::pair<std::size_t, std::size_t> line_and_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, offset - line_start + 1};
}

/// nlohmann's message without its "[json.exception…] parse error at line L, column C: "
/// prefix and the lexer's "last read" buffer: our own position says where the error is.
std::string bare_message(const nlohmann::detail::exception& e) {
  std::string_view text = e.what();
  if (const std::size_t end = text.find("] "); end != std::string_view::npos) text.remove_prefix(end + 2);
  if (text.starts_with("parse error")) {
    if (const std::size_t colon = text.find(": "); colon != std::string_view::npos) text.remove_prefix(colon + 2);
  }
  std::string message(text);
  if (const std::size_t last = message.find("; last read: '"); last != std::string::npos) {
    const std::size_t expected = message.rfind("'; expected ");
    message = message.substr(0, last) +
              (expected != std::string::npos && expected > last ? message.substr(expected + 1) : "");
  }
  return message;
}

/// Builds the DOM from SAX events, keeping the byte offset of a syntax error and rejecting a
/// field given twice in one object.
class DomBuilder : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return add(Json(nullptr)); }
  bool boolean(bool value) override { return add(Json(value)); }
  bool number_integer(number_integer_t value) override { return add(Json(value)); }
  bool number_unsigned(number_unsigned_t value) override { return add(Json(value)); }
  bool number_float(number_float_t value, const string_t&) override { return add(Json(value)); }
  bool string(string_t& value) override { return add(Json(std::move(value))); }
  bool binary(binary_t& value) override { return add(Json(std::move(value))); }
  bool start_object(std::size_t) override { return open(Json::object()); }
  bool start_array(std::size_t) override { return open(Json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& name) override {
    Level& level = stack_.back();
    if (level.value->contains(name)) {
      const std::string parent = open_path();
      duplicate_ = parent.empty() ? name : parent + "." + name;
      return false;
    }
    level.key = std::move(name);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) override {
    // `position` counts the bytes read, the offending one included; a number out of range is
    // reported at its last digit, so point at its first.
    error_offset_ = position == 0 ? 0 : position - 1;
    if (e.id == 406) {
      error_offset_ = error_offset_ + 1 >= token.size() ? error_offset_ + 1 - token.size() : 0;
      error_ = "number " + token + " is out of range";
    } else {
      error_ = bare_message(e);
    }
    return false;
  }

  Json& root() { return root_; }
  const std::string& error() const { return error_; }
  std::size_t error_offset() const { return error_offset_; }
  const std::string& duplicate() const { return duplicate_; }

 private:
  struct Level {
    Json* value;
    std::string key;
  };

  std::string open_path() const {
    std::string path;
    for (std::size_t i = 1; i < stack_.size(); ++i) {
      const Level& parent = stack_[i - 1];
      if (parent.value->is_array()) {
        path += "[" + std::to_string(parent.value->size() - 1) + "]";
      } else {
        if (!path.empty()) path += '.';
        path += parent.key;
      }
    }
    return path;
  }

  Json* place(Json value) {
    if (stack_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Level& level = stack_.back();
    if (level.value->is_array()) {
      level.value->push_back(std::move(value));
      return &level.value->back();
    }
    Json& slot = (*level.value)[level.key];
    slot = std::move(value);
    return &slot;
  }

  bool add(Json value) {
    place(std::move(value));
    return true;
  }

  bool open(Json container) {
    stack_.push_back(Level{place(std::move(container)), {}});
    return true;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  Json root_;
  std::vector<Level> stack_;
  std::string error_;
  std::size_t error_offset_ = 0;
  std::string duplicate_;
};

const char* type_name(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::string: return "a string";
    case Json::value_t::array: return "an array";
    case Json::value_t::object: return "an object";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "a number";
    default: return "binary data";
  }
}

std::string described(const Json& value) {
  if (value.is_array()) {
    const std::size_t n = value.size();
    return "an array of " + std::to_string(n) + (n == 1 ? " element" : " elements");
  }
  return type_name(value);
}

Json parse_json(std::string_view text, std::string_view source) {
  DomBuilder builder;
  if (Json::sax_parse(text.begin(), text.end(), &builder)) return std::move(builder.root());
  if (!builder.duplicate().empty())
    throw TrajectoryError(std::string(source) + ": " + builder.duplicate() + ": field given twice");
  const auto [line, column] = line_and_column(text, builder.error_offset());
  throw TrajectoryError(std::string(source) + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                        builder.error());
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
