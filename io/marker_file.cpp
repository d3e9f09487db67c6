// SPDX-License-Identifier: Apache-2.0
#include "io/marker_file.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "io/input_file.h"
#include "io/message_value.h"
#include "io/number_text.h"
#include "nodes/error.h"
#include "nodes/utf8.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kSpace = " \t\r";

std::string_view trim(std::string_view s) {
  std::size_t first = s.find_first_not_of(kSpace);
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(kSpace) - first + 1);
}

/// The fields of one CSV line (RFC 4180 quoting, spaces around fields trimmed), or the problem.
std::optional<std::string> split_fields(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && kSpace.find(line[i]) != std::string_view::npos) ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      for (++i;; ++i) {
        if (i >= line.size()) return "a quoted field has no closing quote";
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            ++i;
          } else {
            break;
          }
        } else {
          field += line[i];
        }
      }
      ++i;
      while (i < line.size() && kSpace.find(line[i]) != std::string_view::npos) ++i;
      if (i < line.size() && line[i] != ',') return "text after a closing quote";
    } else {
      std::size_t comma = line.find(',', i);
      std::string_view raw = line.substr(i, comma == std::string_view::npos ? comma : comma - i);
      field = std::string(trim(raw));
      i += raw.size();
    }
    fields.push_back(std::move(field));
    if (i >= line.size()) return std::nullopt;
    ++i;  // the comma
  }
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool needs_quotes(const std::string& name) {
  return name.find_first_of(",\"") != std::string::npos || trim(name) != name;
}

}  // namespace

Markers read_marker_file(const fs::path& path) {
  const std::string file = path.string();
  std::ifstream in = open_input_file(path, "markers file");

  int dimensions = 0;
  std::vector<std::string> names;
  std::vector<double> values;
  std::unordered_map<std::string, int> first_line;
  std::vector<std::string> fields;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    std::string_view view(text);
    if (line == 1 && view.substr(0, 3) == "\xEF\xBB\xBF") view.remove_prefix(3);
    if (trim(view).empty()) continue;
    if (auto problem = split_fields(view, fields))
      throw_bad_input(fmt::format("{}:{}: {}", file, line, *problem));

    if (dimensions == 0) {
      std::vector<std::string> header;
      for (const std::string& f : fields) header.push_back(lower(f));
      if (header == std::vector<std::string>{"name", "x", "y"})
        dimensions = 2;
      else if (header == std::vector<std::string>{"name", "x", "y", "z"})
        dimensions = 3;
      else
        throw_bad_input(fmt::format(
            "{}:{}: the first line must be the header name,x,y (2D markers) or name,x,y,z (3D); "
            "got '{}'",
            file, line, trim(view)));
      continue;
    }

    if (int(fields.size()) != dimensions + 1)
      throw_bad_input(fmt::format("{}:{}: {} field{}; the header says {} ({})", file, line,
                                  fields.size(), fields.size() == 1 ? "" : "s", dimensions + 1,
                                  dimensions == 2 ? "name,x,y" : "name,x,y,z"));
    if (fields[0].empty())
      throw_bad_input(fmt::format("{}:{}: the marker has no name", file, line));
    // Names go into JSON reports and on screen, which hold text, not arbitrary bytes.
    for (std::size_t at = 0; at < fields[0].size();) {
      const Utf8CodePoint c = utf8_code_point(fields[0], at);
      if (!c.well_formed)
        throw_bad_input(fmt::format("{}:{}: the marker name {} is not UTF-8 text (byte {})", file,
                                    line, quote_for_message(fields[0]), at + 1));
      at = c.end;
    }
    auto [it, inserted] = first_line.emplace(fields[0], line);
    if (!inserted)
      throw_bad_input(fmt::format("{}:{}: the marker '{}' appears twice (first on line {})", file,
                                  line, fields[0], it->second));
    for (int c = 1; c <= dimensions; ++c) {
      std::optional<double> v = parse_number(fields[std::size_t(c)]);
      const char* axis = c == 1 ? "x" : c == 2 ? "y" : "z";
      if (!v)
        throw_bad_input(fmt::format("{}:{}: {} of '{}' is '{}', not a number", file, line, axis,
                                    fields[0], fields[std::size_t(c)]));
      if (!std::isfinite(*v))
        throw_bad_input(fmt::format("{}:{}: {} of '{}' is '{}', not a finite number", file, line,
                                    axis, fields[0], fields[std::size_t(c)]));
      values.push_back(*v);
    }
    if (names.size() == std::size_t(kMaxMarkers))
      throw_bad_input(fmt::format("{}:{}: more than {} markers; a markers file holds at most {}",
                                  file, line, kMaxMarkers, kMaxMarkers));
    names.push_back(fields[0]);
  }
  if (in.bad()) throw_bad_input(fmt::format("{}: reading failed", file));
  if (dimensions == 0)
    throw_bad_input(
        fmt::format("{}: is empty; a markers file starts with the header name,x,y or "
                    "name,x,y,z",
                    file));
  if (names.empty()) throw_bad_input(fmt::format("{}: holds no markers, only the header", file));

  Markers markers;
  markers.names = std::move(names);
  markers.positions.resize(Eigen::Index(markers.names.size()), dimensions);
  for (Eigen::Index r = 0; r < markers.positions.rows(); ++r)
    for (int c = 0; c < dimensions; ++c)
      markers.positions(r, c) = values[std::size_t(r * dimensions + c)];
  return markers;
}

void write_marker_file(AtomicOutput& out, const Markers& markers) {
  const std::string target = out.target().string();
  const int dimensions = markers.dimensions();
  if (dimensions != 2 && dimensions != 3)
    throw_processing(fmt::format("{}: markers have {} coordinates; a markers file holds 2 or 3",
                                 target, dimensions));
  if (markers.positions.rows() != markers.size())
    throw_processing(fmt::format("{}: {} names for {} marker positions", target, markers.size(),
                                 markers.positions.rows()));
  std::unordered_map<std::string, int> seen;
  std::string text = dimensions == 2 ? "name,x,y\n" : "name,x,y,z\n";
  for (int i = 0; i < markers.size(); ++i) {
    const std::string& name = markers.names[std::size_t(i)];
    if (name.empty() || name.find_first_of("\r\n") != std::string::npos ||
        !seen.emplace(name, i).second)
      throw_processing(fmt::format("{}: marker {} has an empty, repeated or multi-line name '{}'",
                                   target, i + 1, name));
    if (!markers.positions.row(i).allFinite())
      throw_processing(
          fmt::format("{}: the marker '{}' has a coordinate that is not finite", target, name));
    if (needs_quotes(name)) {
      std::string quoted;
      for (char c : name) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
      text += fmt::format("\"{}\"", quoted);
    } else {
      text += name;
    }
    for (int c = 0; c < dimensions; ++c)
      text += fmt::format(",{}", format_number(markers.positions(i, c)));
    text += '\n';
  }
  out.commit_text(text);
}

}  // namespace crease
