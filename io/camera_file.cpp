// SPDX-License-Identifier: Apache-2.0
#include "io/camera_file.h"

#include <fmt/format.h>

#include "io/json_file.h"

namespace crease {
namespace fs = std::filesystem;
namespace {

Eigen::Matrix3d read_matrix(const JsonValue& value) {
  std::vector<JsonValue> rows = value.array();
  if (rows.size() != 3)
    value.fail(fmt::format("expected 3 rows of 3 numbers, got {} rows", rows.size()));
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    std::vector<JsonValue> row = rows[std::size_t(r)].array();
    if (row.size() != 3)
      rows[std::size_t(r)].fail(fmt::format("expected 3 numbers, got {}", row.size()));
    for (int c = 0; c < 3; ++c) m(r, c) = row[std::size_t(c)].number();
  }
  return m;
}

int read_size(const JsonValue& value) {
  double v = value.number();
  if (v != double(int(v)) || v <= 0)
    value.fail(fmt::format("expected a positive whole number, got {}", v));
  return int(v);
}

Camera read_camera(const JsonValue& value) {
  value.require_object({"width", "height", "K", "R", "t"});
  Camera camera;
  camera.width = read_size(value["width"]);
  camera.height = read_size(value["height"]);
  camera.K = read_matrix(value["K"]);
  camera.R = read_matrix(value["R"]);
  JsonValue t = value["t"];
  std::vector<JsonValue> elements = t.array();
  if (elements.size() != 3) t.fail(fmt::format("expected 3 numbers, got {}", elements.size()));
  for (int i = 0; i < 3; ++i) camera.t[i] = elements[std::size_t(i)].number();
  std::string where = value.where().empty()
                          ? value.file().string()
                          : fmt::format("{}: {}", value.file().string(), value.where());
  validate_camera(camera, where);
  return camera;
}

nlohmann::ordered_json matrix_json(const Eigen::Matrix3d& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

nlohmann::ordered_json camera_json(const Camera& camera) {
  nlohmann::ordered_json json;
  json["width"] = camera.width;
  json["height"] = camera.height;
  json["K"] = matrix_json(camera.K);
  json["R"] = matrix_json(camera.R);
  json["t"] = {camera.t.x(), camera.t.y(), camera.t.z()};
  return json;
}

}  // namespace

Camera read_camera_file(const fs::path& path) {
  const nlohmann::json document = read_json_file(path);
  return read_camera(JsonValue(path, document, ""));
}

CameraPair read_camera_pair_file(const fs::path& path) {
  const nlohmann::json document = read_json_file(path);
  const JsonValue root(path, document, "");
  root.require_object({"left", "right"});
  return {read_camera(root["left"]), read_camera(root["right"])};
}

void write_camera_file(AtomicOutput& out, const Camera& camera) {
  validate_camera(camera, out.target().string());
  write_json_text(out.temporary(), out.target().filename().string(), camera_json(camera));
  out.commit();
}

void write_camera_pair_file(AtomicOutput& out, const CameraPair& cameras) {
  validate_camera(cameras.left, out.target().string() + ": left");
  validate_camera(cameras.right, out.target().string() + ": right");
  nlohmann::ordered_json json;
  json["left"] = camera_json(cameras.left);
  json["right"] = camera_json(cameras.right);
  write_json_text(out.temporary(), out.target().filename().string(), json);
  out.commit();
}

}  // namespace crease
