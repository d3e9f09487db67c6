// SPDX-License-Identifier: Apache-2.0
#include "io/json_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "io/input_file.h"
#include "io/message_value.h"
#include "nodes/error.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

std::string member_path(const std::string& where, std::string_view key) {
  return where.empty() ? std::string(key) : fmt::format("{}.{}", where, key);
}

std::string type_name(const nlohmann::json& j) {
  if (j.is_string()) return fmt::format("the string \"{}\"", j.get<std::string>());
  if (j.is_number() || j.is_boolean() || j.is_null()) return j.dump();
  return j.is_object() ? "an object" : "an array";
}

/// Where the parser is, for the duplicate-key check: one frame per open object or array.
struct Frame {
  bool object = false;
  std::set<std::string> keys;
  std::string key;
  long index = -1;
};

std::string frames_path(const std::vector<Frame>& frames) {
  std::string path;
  // frames[0] is the root; each later frame is a member or element of the one before.
  for (std::size_t f = 0; f + 1 < frames.size(); ++f)
    path = frames[f].object ? member_path(path, frames[f].key)
                            : fmt::format("{}[{}]", path, frames[f].index);
  return path;
}

/// "parse error at line 2, column 5: syntax error while parsing ..." → "syntax error while ...".
std::string parse_problem(const std::string& what) {
  std::size_t at = what.find("parse error");
  std::size_t colon = at == std::string::npos ? std::string::npos : what.find(": ", at);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

}  // namespace

void JsonValue::fail(std::string_view problem) const {
  throw_bad_input(fmt::format("{}: {}: {}", file_->string(),
                              where_.empty() ? "the document" : where_, problem));
}

void JsonValue::require_object(std::initializer_list<std::string_view> known) const {
  if (!value_->is_object()) fail(fmt::format("expected an object, got {}", type_name(*value_)));
  std::vector<std::string> unknown;
  for (const auto& [key, _] : value_->items())
    if (std::find(known.begin(), known.end(), key) == known.end()) unknown.push_back(key);
  if (!unknown.empty())
    fail(fmt::format("unknown key{} {}; known keys are {}", unknown.size() == 1 ? "" : "s",
                     fmt::join(unknown, ", "), fmt::join(known, ", ")));
}

bool JsonValue::has(std::string_view key) const {
  return value_->is_object() && value_->contains(key);
}

JsonValue JsonValue::operator[](std::string_view key) const {
  if (!value_->is_object()) fail(fmt::format("expected an object, got {}", type_name(*value_)));
  auto it = value_->find(key);
  if (it == value_->end()) fail(fmt::format("missing the key \"{}\"", key));
  return {*file_, *it, member_path(where_, key)};
}

JsonValue JsonValue::operator[](std::size_t i) const {
  return {*file_, value_->at(i), fmt::format("{}[{}]", where_, i)};
}

std::string JsonValue::string(std::string_view what) const {
  if (!value_->is_string()) fail(fmt::format("expected {}, got {}", what, type_name(*value_)));
  std::string s = value_->get<std::string>();
  if (s.empty()) fail(fmt::format("expected {}, got an empty string", what));
  return s;
}

double JsonValue::number() const {
  if (!value_->is_number()) fail(fmt::format("expected a number, got {}", type_name(*value_)));
  double v = value_->get<double>();
  if (!std::isfinite(v)) fail(fmt::format("{} is not a finite number", value_->dump()));
  return v;
}

std::vector<JsonValue> JsonValue::array(std::size_t min_size) const {
  if (!value_->is_array()) fail(fmt::format("expected an array, got {}", type_name(*value_)));
  if (value_->size() < min_size)
    fail(fmt::format("expected at least {} element{}, got {}", min_size, min_size == 1 ? "" : "s",
                     value_->size()));
  std::vector<JsonValue> elements;
  for (std::size_t i = 0; i < value_->size(); ++i) elements.push_back((*this)[i]);
  return elements;
}

std::vector<std::string> JsonValue::string_list() const {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const JsonValue& element : array()) {
    std::string name = element.string("a name (a string)");
    if (!seen.insert(name).second) element.fail(fmt::format("\"{}\" is listed twice", name));
    names.push_back(std::move(name));
  }
  return names;
}

nlohmann::json read_json_file(const fs::path& path) {
  const std::string text = read_input_file(path, "JSON file");

  std::vector<Frame> frames;
  auto track = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (!frames.empty() && !frames.back().object) ++frames.back().index;
        frames.push_back({event == Event::object_start, {}, {}, -1});
        break;
      case Event::object_end:
      case Event::array_end:
        frames.pop_back();
        break;
      case Event::key:
        frames.back().key = parsed.get<std::string>();
        if (!frames.back().keys.insert(frames.back().key).second) {
          frames.back().key.clear();  // the path of the object, not of the repeated member
          std::string where = frames_path(frames);
          throw_bad_input(fmt::format("{}: {}: the key \"{}\" appears twice", path.string(),
                                      where.empty() ? "the document" : where,
                                      parsed.get<std::string>()));
        }
        break;
      case Event::value:
        if (!frames.empty() && !frames.back().object) ++frames.back().index;
        break;
    }
    return true;
  };
  // Line and column (from 1) of byte `end` (from 0).
  const auto place = [&](std::size_t end) {
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < std::min(end, text.size()); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    return fmt::format("{}:{}:{}", path.string(), line, column);
  };
  try {
    return nlohmann::json::parse(text, track);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte counts from 1 and points at the character that broke the syntax.
    throw_bad_input(fmt::format("{}: not valid JSON: {}", place(e.byte > 0 ? e.byte - 1 : 0),
                                parse_problem(e.what())));
  } catch (const nlohmann::json::out_of_range& e) {
    // The one range error of parsing, 406: a number beyond a double's range ("1E400"). It
    // carries the number's text, not its place: the place is that text's first occurrence.
    const std::string what = e.what();
    const std::size_t open = what.find('\''), close = what.rfind('\'');
    const std::string number =
        open != std::string::npos && close > open ? what.substr(open + 1, close - open - 1) : "";
    const std::size_t at = number.empty() ? std::string::npos : text.find(number);
    throw_bad_input(fmt::format("{}: not valid JSON: the number {} is beyond a double's range",
                                at == std::string::npos ? path.string() : place(at),
                                quote_for_message(number)));
  }
}

void write_json_text(const fs::path& temporary, const std::string& target_name,
                     const nlohmann::ordered_json& json) {
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  out << json.dump(2) << '\n';
  out.close();
  if (!out) throw_processing(fmt::format("{}: writing failed", target_name));
}

}  // namespace crease
