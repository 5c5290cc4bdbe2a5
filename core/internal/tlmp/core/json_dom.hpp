#pragma once
/// \file
/// Internal (not a public header: it exposes nlohmann-json): the strict JSON reading shared by
/// the world files (abstraction) and the trajectory files (hybrid). A SAX-built DOM that
/// rejects a field given twice and keeps the byte offset of a syntax error, so that messages
/// read `SOURCE:LINE:COLUMN: …` and `SOURCE: PATH: …`, and the value descriptions used in them.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tlmp/core/text_line.hpp"

namespace tlmp::core::json {

using Json = nlohmann::json;

inline std::string field_path(std::string_view path, std::string_view field) {
  return path.empty() ? std::string(field) : std::string(path) + "." + std::string(field);
}

inline std::string element_path(std::string_view path, std::size_t index) {
  return std::string(path) + "[" + std::to_string(index) + "]";
}


/// nlohmann's message without its "[json.exception…] parse error at line L, column C: "
/// prefix (we print our own position).
inline std::string bare_message(const nlohmann::detail::exception& e) {
  std::string_view text = e.what();
  if (const std::size_t end = text.find("] "); end != std::string_view::npos) text.remove_prefix(end + 2);
  if (text.starts_with("parse error")) {
    if (const std::size_t colon = text.find(": "); colon != std::string_view::npos) text.remove_prefix(colon + 2);
  }
  // "; last read: '…'" shows the lexer's buffer, which may begin tokens earlier than the
  // error: our column says where it is.
  std::string message(text);
  if (const std::size_t last = message.find("; last read: '"); last != std::string::npos) {
    const std::size_t expected = message.rfind("'; expected ");
    message = message.substr(0, last) + (expected != std::string::npos && expected > last ? message.substr(expected + 1) : "");
  }
  return message;
}

/// Builds the DOM from nlohmann's SAX events, as its own DOM parser does, and in addition
/// rejects a field given twice in one object (nlohmann would keep the last silently) and keeps
/// the position of a syntax error, which the exception-based interface only reports in text.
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
      duplicate_ = field_path(open_path(), name);
      return false;
    }
    level.key = std::move(name);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) override {
    // `position` counts the bytes read, the offending one included. A number that overflows
    // is reported at its last digit: point at its first.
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
  /// The path of a field given twice, if that stopped the parse.
  const std::string& duplicate() const { return duplicate_; }

 private:
  /// An open array or object; for an object, the key of the value being read.
  struct Level {
    Json* value;
    std::string key;
  };

  /// The path of the innermost open container, built only when needed: a path per level would
  /// cost memory quadratic in the nesting depth.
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

  /// Places a value in the open container (or as the root) and returns where it went.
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

inline const char* type_name(const Json& value) {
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

inline std::string described(const Json& value) {
  if (value.is_array()) {
    const std::size_t n = value.size();
    return "an array of " + std::to_string(n) + (n == 1 ? " element" : " elements");
  }
  return type_name(value);
}


/// Parses `text` strictly; a syntax error or a field given twice throws `Error` with
/// `SOURCE:LINE:COLUMN: message` or `SOURCE: PATH: field given twice`.
template <typename Error>
Json parse_strict(std::string_view text, std::string_view source) {
  DomBuilder builder;
  if (Json::sax_parse(text.begin(), text.end(), &builder)) return std::move(builder.root());
  if (!builder.duplicate().empty()) {
    throw Error(std::string(source) + ": " + builder.duplicate() + ": field given twice");
  }
  const std::size_t offset = std::min(builder.error_offset(), text.size());
  const TextLine at = line_at(text, offset);
  throw Error(std::string(source) + ":" + std::to_string(at.line) + ":" +
              std::to_string(offset - at.begin + 1) + ": " + builder.error());
}

}  // namespace tlmp::core::json
