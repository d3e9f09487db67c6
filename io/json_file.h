// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "nodes/error.h"

namespace crease {

/// A value read from a JSON file, with where it is, so that every complaint about it can say
/// "EXAMPLES.json: examples[2].detail: expected a file name (a string), got 3".
///
/// Locations are JSON paths from the document's root ("examples[2].detail"; "the document" for
/// the root itself): nlohmann::json keeps no source positions once parsed, and a path names the
/// value unambiguously. Syntax errors, found while parsing, are reported by line and column.
class JsonValue {
 public:
  JsonValue(const std::filesystem::path& file, const nlohmann::json& value, std::string where)
      : file_(&file), value_(&value), where_(std::move(where)) {}

  const nlohmann::json& json() const { return *value_; }
  const std::string& where() const { return where_; }
  const std::filesystem::path& file() const { return *file_; }

  /// Throws BadInput "FILE: WHERE: problem".
  [[noreturn]] void fail(std::string_view problem) const;

  /// Runs `read` (which reads the file this value names), turning a BadInput from it into one
  /// that also says where the file was named: "scene.json: meshes[0].obj: face.obj:12: ...".
  template <class Read>
  auto reading(Read&& read) const {
    try {
      return read();
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::BadInput) throw;
      fail(e.what());
    }
  }

  /// Throws unless this is an object whose keys are all among `known` (listing the unknown ones
  /// and the known ones: a misspelt key is an error, not silently ignored).
  void require_object(std::initializer_list<std::string_view> known) const;
  bool has(std::string_view key) const;
  /// The member `key` of this object; throws naming it when absent.
  JsonValue operator[](std::string_view key) const;
  /// Element i of this array.
  JsonValue operator[](std::size_t i) const;

  /// This value as a non-empty string; throws unless it is one.
  std::string string(std::string_view what = "a string") const;
  /// This value as a finite number; throws unless it is one.
  double number() const;
  /// This value as an array (throws otherwise) of `min_size` or more elements.
  std::vector<JsonValue> array(std::size_t min_size = 0) const;
  /// This value as an array of non-empty strings, each at most once.
  std::vector<std::string> string_list() const;

 private:
  const std::filesystem::path* file_;
  const nlohmann::json* value_;
  std::string where_;
};

/// Reads and parses a JSON file. Throws BadInput naming the file when it is missing or
/// unreadable, with `FILE:LINE:COLUMN` for a syntax error (1-based; the column counts bytes and
/// points at the last character the parser read: the end of the offending token, as nlohmann's
/// own messages place it), and with the path of any object that
/// repeats a key (the standard leaves duplicate keys undefined; nlohmann keeps the last
/// silently, so a repeated example or weight would vanish).
nlohmann::json read_json_file(const std::filesystem::path& path);

/// Text `json` indented by two spaces with a final newline, to `path` as a whole.
/// Used through AtomicOutput::temporary(), so an error leaves nothing behind.
void write_json_text(const std::filesystem::path& temporary, const std::string& target_name,
                     const nlohmann::ordered_json& json);

}  // namespace crease
