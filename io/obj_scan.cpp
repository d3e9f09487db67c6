// SPDX-License-Identifier: Apache-2.0
#include "io/obj_scan.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>

#include <fmt/format.h>

#include "io/number_text.h"
#include "nodes/error.h"

namespace crease {
namespace {

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (true) {
    i = line.find_first_not_of(" \t", i);
    if (i == std::string_view::npos) return words;
    std::size_t end = line.find_first_of(" \t", i);
    words.push_back(line.substr(i, end == std::string_view::npos ? end : end - i));
    if (end == std::string_view::npos) return words;
    i = end;
  }
}

std::optional<int> parse_index(std::string_view text) {
  int value = 0;
  auto [end, err] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (err != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

/// One element kind that faces refer to: how many the file has defined so far, and the largest
/// positive index seen, with the line that used it (checked at the end, when all are defined).
struct Referenced {
  const char* what;     ///< "vertex"
  const char* plural;   ///< "vertices"
  const char* keyword;  ///< "v"
  std::size_t defined = 0;
  int largest = 0;
  int largest_line = 0;
};

class Scanner {
 public:
  explicit Scanner(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw_bad_input(fmt::format("{}:{}: {}", file_, line_, problem));
  }

  void line(int number, std::string_view text) {
    line_ = number;
    const std::vector<std::string_view> words = split_words(text);
    if (words.empty() || words[0][0] == '#') return;
    const std::string_view keyword = words[0];
    if (keyword == "v") {
      std::vector<double> v = numbers(words);
      if (v.size() != 3 && v.size() != 4 && v.size() != 6)
        fail(fmt::format(
            "a vertex (v) needs x y z (then optionally w, or r g b); this one has {} number{}",
            v.size(), v.size() == 1 ? "" : "s"));
      scan_.positions.emplace_back(v[0], v[1], v[2]);
      positions_.defined = scan_.positions.size();
    } else if (keyword == "vt") {
      std::vector<double> v = numbers(words);
      if (v.size() != 2 && v.size() != 3)
        fail(fmt::format(
            "a texture coordinate (vt) needs u and v (then optionally w); this one has {} "
            "number{}",
            v.size(), v.size() == 1 ? "" : "s"));
      scan_.uvs.emplace_back(v[0], v[1]);
      uvs_.defined = scan_.uvs.size();
    } else if (keyword == "vn") {
      std::vector<double> v = numbers(words);
      if (v.size() != 3)
        fail(fmt::format("a normal (vn) needs x y z; this one has {} number{}", v.size(),
                         v.size() == 1 ? "" : "s"));
      scan_.normals.emplace_back(v[0], v[1], v[2]);
      normals_.defined = scan_.normals.size();
    } else if (keyword == "f") {
      face(words);
    }
  }

  ObjScan finish() {
    for (Referenced* r : {&positions_, &uvs_, &normals_})
      if (std::size_t(r->largest) > r->defined) {
        line_ = r->largest_line;
        fail(fmt::format("the {} index {} is out of range: the file defines {} {} ({})", r->what,
                         r->largest, r->defined, r->defined == 1 ? r->what : r->plural,
                         r->keyword));
      }
    if (scan_.face_sizes.empty())
      throw_bad_input(
          fmt::format("{}: holds no faces (f lines); a mesh needs at least one", file_));
    return std::move(scan_);
  }

 private:
  std::vector<double> numbers(const std::vector<std::string_view>& words) const {
    std::vector<double> values;
    for (std::size_t i = 1; i < words.size(); ++i) {
      std::optional<double> v = parse_number(words[i]);
      if (!v) fail(fmt::format("'{}' is not a number", words[i]));
      if (!std::isfinite(*v)) fail(fmt::format("'{}' is not a finite number", words[i]));
      values.push_back(*v);
    }
    return values;
  }

  /// Resolves one index of a corner: positive counts from 1, negative back from the last defined.
  void reference(std::string_view text, std::string_view corner, Referenced& r) {
    std::optional<int> index = parse_index(text);
    if (!index)
      fail(
          fmt::format("'{}' is not a corner: expected v, v/vt, v//vn or v/vt/vn with whole "
                      "numbers (is the line cut short?)",
                      corner));
    if (*index == 0)
      fail(fmt::format("'{}' has the {} index 0; OBJ counts from 1 (or back from -1)", corner,
                       r.what));
    if (*index < 0) {
      if (std::size_t(-std::int64_t(*index)) > r.defined)
        fail(
            fmt::format("'{}': the {} index {} reaches before the first {}; only {} are defined "
                        "above this line",
                        corner, r.what, *index, r.what, r.defined));
    } else if (*index > r.largest) {
      r.largest = *index;
      r.largest_line = line_;
    }
  }

  void face(const std::vector<std::string_view>& words) {
    const std::size_t corners = words.size() - 1;
    if (corners < 3)
      fail(
          fmt::format("a face (f) needs at least 3 corners; this one has {} (is the line cut "
                      "short?)",
                      corners));
    // tinyobjloader counts a face's corners in an unsigned char.
    if (corners > 255)
      fail(
          fmt::format("a face with {} corners; faces of more than 255 are not supported", corners));
    bool first_has_uv = false, first_has_normal = false;
    for (std::size_t c = 1; c < words.size(); ++c) {
      const std::string_view corner = words[c];
      std::array<std::string_view, 3> parts;
      std::size_t count = 0, start = 0;
      while (true) {
        const std::size_t slash = corner.find('/', start);
        if (count == 3) fail(fmt::format("'{}' is not a corner: more than three indices", corner));
        parts[count++] =
            corner.substr(start, slash == std::string_view::npos ? slash : slash - start);
        if (slash == std::string_view::npos) break;
        start = slash + 1;
      }
      reference(parts[0], corner, positions_);
      // "v//vn" leaves the middle part empty; "v/" or "v/vt/" is a cut corner, which
      // parse_index rejects.
      const bool has_uv = count >= 2 && !(count == 3 && parts[1].empty());
      const bool has_normal = count == 3;
      if (has_uv) reference(parts[1], corner, uvs_);
      if (has_normal) reference(parts[2], corner, normals_);
      if (c == 1) {
        first_has_uv = has_uv;
        first_has_normal = has_normal;
      } else if (has_uv != first_has_uv || has_normal != first_has_normal) {
        fail(
            fmt::format("the corners '{}' and '{}' have different forms; a face's corners must "
                        "all be v, all v/vt, all v//vn or all v/vt/vn",
                        words[1], corner));
      }
    }
    if (scan_.face_sizes.empty()) {
      first_face_line_ = line_;
      scan_.faces_have_uvs = first_has_uv;
      scan_.faces_have_normals = first_has_normal;
    } else if (first_has_uv != scan_.faces_have_uvs ||
               first_has_normal != scan_.faces_have_normals) {
      const bool uv = first_has_uv != scan_.faces_have_uvs;
      const char* what = uv ? "texture coordinates" : "normals";
      fail((uv ? first_has_uv : first_has_normal)
               ? fmt::format("this face has {} but the first face (line {}) has none; Crease needs "
                             "{} on every face or on none",
                             what, first_face_line_, what)
               : fmt::format("this face has no {} but the first face (line {}) has them; Crease "
                             "needs {} on every face or on none",
                             what, first_face_line_, what));
    }
    scan_.face_sizes.push_back(int(corners));
  }

  const std::string& file_;
  int line_ = 0;
  int first_face_line_ = 0;
  ObjScan scan_;
  Referenced positions_{"vertex", "vertices", "v"};
  Referenced uvs_{"texture coordinate", "texture coordinates", "vt"};
  Referenced normals_{"normal", "normals", "vn"};
};

}  // namespace

ObjScan scan_obj(std::string_view text, const std::string& file) {
  Scanner scanner(file);
  int number = 0;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    scanner.line(++number, line);
    start = end + 1;
  }
  return scanner.finish();
}

}  // namespace crease
