// SPDX-License-Identifier: Apache-2.0
#include "io/light_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "io/input_file.h"
#include "nodes/error.h"
#include "nodes/normals/light_direction.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

/// The numbers of one non-blank line, and where it was.
struct Row {
  int line = 0;
  std::vector<float> values;
};

/// Every non-blank, non-comment line of `path` as finite numbers.
std::vector<Row> read_rows(const fs::path& path) {
  std::ifstream in = open_input_file(path, "lights file");

  std::vector<Row> rows;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    std::string_view rest(text);
    rest = rest.substr(0, rest.find('#'));
    Row row{line, {}};
    while (true) {
      std::size_t start = rest.find_first_not_of(" \t\r,");
      if (start == std::string_view::npos) break;
      rest.remove_prefix(start);
      std::string_view token = rest.substr(0, rest.find_first_of(" \t\r,"));
      rest.remove_prefix(token.size());
      // from_chars takes no leading '+', which hand-written files do use.
      std::string_view digits =
          token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+'
              ? token.substr(1)
              : token;
      float value = 0;
      auto [end, err] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
      if (err == std::errc::invalid_argument || end != digits.data() + digits.size())
        throw_bad_input(fmt::format("{}:{}: '{}' is not a number", path.string(), line, token));
      if (err != std::errc() || !std::isfinite(value))
        throw_bad_input(
            fmt::format("{}:{}: '{}' is not a finite number", path.string(), line, token));
      row.values.push_back(value);
    }
    if (!row.values.empty()) rows.push_back(std::move(row));
  }
  if (in.bad()) throw_bad_input(fmt::format("{}: reading failed", path.string()));
  return rows;
}

Eigen::Vector3f intensity(const fs::path& path, const Row& row, std::size_t first) {
  Eigen::Vector3f e(row.values[first], row.values[first + 1], row.values[first + 2]);
  if (!(e.minCoeff() > 0))
    throw_bad_input(
        fmt::format("{}:{}: the intensity ({}, {}, {}) must be positive in every channel",
                    path.string(), row.line, e.x(), e.y(), e.z()));
  return e;
}

}  // namespace

std::vector<PhotometricLight> read_light_file(const fs::path& path) {
  std::vector<PhotometricLight> lights;
  for (const Row& row : read_rows(path)) {
    if (row.values.size() != 3 && row.values.size() != 6)
      throw_bad_input(fmt::format("{}:{}: {} number(s); a light is x y z or x y z r g b",
                                  path.string(), row.line, row.values.size()));
    PhotometricLight light;
    light.direction = unit_light({row.values[0], row.values[1], row.values[2]},
                                 fmt::format("{}:{}", path.string(), row.line));
    if (row.values.size() == 6) light.intensity = intensity(path, row, 3);
    lights.push_back(light);
  }
  if (lights.empty()) throw_bad_input(fmt::format("{}: holds no lights", path.string()));
  return lights;
}

void read_light_intensities(const fs::path& path, std::vector<PhotometricLight>& lights) {
  std::vector<Row> rows = read_rows(path);
  if (rows.size() != lights.size())
    throw_bad_input(
        fmt::format("{}: {} intensities for {} lights", path.string(), rows.size(), lights.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].values.size() != 3)
      throw_bad_input(fmt::format("{}:{}: {} number(s); an intensity is r g b", path.string(),
                                  rows[i].line, rows[i].values.size()));
    lights[i].intensity = intensity(path, rows[i], 0);
  }
}

}  // namespace crease
