// SPDX-License-Identifier: Apache-2.0
// Camera JSON and CAMS.json (docs/formats/cameras.md): exact round trips, and every fault a
// BadInput naming the file and the JSON path (or the matrix) at fault.
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/atomic_output.h"
#include "io/camera_file.h"
#include "tests/expect_error.h"
#include "tests/test_files.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::expect_bad_input;
using test::TempDir;
using test::write_text;

/// A camera whose numbers have no short decimal form, so a lossy writer would show.
Camera awkward_camera(double angle) {
  Camera c;
  c.width = 1920;
  c.height = 1080;
  c.K << 2000.0 / 3.0 * 4.1, 0.1 / 7.0, 960.5 + 1e-9, 0, 2718.281828459045, 540.0 / 7.0, 0, 0, 1;
  c.R = Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  c.t = Eigen::Vector3d(1.0 / 3.0, -std::sqrt(2.0), 600.0 + std::numbers::pi);
  return c;
}

void expect_same(const Camera& a, const Camera& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(a.K(i), b.K(i)) << "K element " << i;
  for (int i = 0; i < 9; ++i) EXPECT_EQ(a.R(i), b.R(i)) << "R element " << i;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.t(i), b.t(i)) << "t element " << i;
}

std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(CameraFile, RoundTripsExactly) {
  TempDir dir;
  const Camera left = awkward_camera(0.3), right = awkward_camera(-0.7);
  {
    AtomicOutput out(dir / "left.json", {});
    write_camera_file(out, left);
  }
  {
    AtomicOutput out(dir / "right.json", {});
    write_camera_file(out, right);
  }
  expect_same(read_camera_file(dir / "left.json"), left);
  // CAMS.json holds the same objects under "left" and "right".
  write_text(dir / "cams.json",
             fmt::format("{{\"left\": {}, \"right\": {}}}", file_text(dir / "left.json"),
                         file_text(dir / "right.json")));
  const CameraPair pair = read_camera_pair_file(dir / "cams.json");
  expect_same(pair.left, left);
  expect_same(pair.right, right);
}

// A valid camera's JSON with one member replaced by `key: value` (or removed when value is "").
std::string camera_json(const std::string& key = "", const std::string& value = "") {
  const std::vector<std::pair<std::string, std::string>> members = {
      {"width", "1600"},
      {"height", "1200"},
      {"K", "[[2000, 0, 800], [0, 2000, 600], [0, 0, 1]]"},
      {"R", "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]"},
      {"t", "[0, 0, 500]"}};
  std::string text = "{";
  for (const auto& [k, v] : members) {
    if (k == key && value.empty()) continue;
    text += fmt::format("{}\"{}\": {}", text.size() > 1 ? ", " : "", k, k == key ? value : v);
  }
  return text + "}";
}

TEST(CameraFile, FaultsNameTheFileAndThePlace) {
  TempDir dir;
  const fs::path cam = dir / "cam.json";
  auto single = [&](const std::string& key, const std::string& value,
                    std::initializer_list<std::string> needles) {
    write_text(cam, camera_json(key, value));
    expect_bad_input([&] { read_camera_file(cam); }, needles);
  };
  const std::string f = cam.string();
  single("K", "[[0, 0, 800], [0, 2000, 600], [0, 0, 1]]", {f, "K is singular"});
  single("K", "[[2000, 0, 800], [0, 2000, 600], [0, 0, 0]]", {f, "K[2][2] must be 1"});
  single("K", "[[2000, 0, 800], [5, 2000, 600], [0, 0, 1]]", {f, "upper triangular"});
  single("R", "[[1, 0, 0], [0, 1.01, 0], [0, 0, 1]]", {f, "R is not orthonormal"});
  single("R", "[[1, 0, 0], [0, 1, 0], [0, 0, -1]]", {f, "R is a reflection"});
  single("t", "", {f, "the document", "missing the key \"t\""});
  single("K", "[[2000, 0, 800], [0, 2000, 600]]", {f, "K: expected 3 rows of 3 numbers, got 2"});
  single("K", "[[2000, 0, 800], [0, 2000], [0, 0, 1]]", {f, "K[1]: expected 3 numbers, got 2"});
  single("R", "[[1, 0, 0], [0, \"1\", 0], [0, 0, 1]]", {f, "R[1][1]: expected a number"});
  single("t", "[0, 0, 500, 1]", {f, "t: expected 3 numbers, got 4"});
  single("t", "{\"z\": 500}", {f, "t: expected an array"});
  single("width", "1600.5", {f, "width: expected a positive whole number"});
  single("height", "0", {f, "height: expected a positive whole number"});
  write_text(cam, "{\"width\": 1600, \"height\": 1200, \"k\": [], \"R\": [], \"t\": []}");
  expect_bad_input([&] { read_camera_file(cam); }, {f, "unknown key k"});
  write_text(cam, "{\"width\": 1600,\n \"height\": }");
  expect_bad_input([&] { read_camera_file(cam); }, {f + ":2:", "not valid JSON"});
  expect_bad_input([&] { read_camera_file(dir / "absent.json"); }, {"absent.json", "no such file"});

  // In CAMS.json the place starts with the view.
  const fs::path cams = dir / "cams.json";
  const std::string c = cams.string();
  auto pair = [&](const std::string& right, std::initializer_list<std::string> needles) {
    write_text(cams, fmt::format("{{\"left\": {}, \"right\": {}}}", camera_json(), right));
    expect_bad_input([&] { read_camera_pair_file(cams); }, needles);
  };
  pair(camera_json("R", "[[1, 0, 0], [0, 1, 0], [0, 0, -1]]"), {c, "right: R is a reflection"});
  pair(camera_json("K", "[[2000, 0, 800], [0, -2000, 600], [0, 0, 1]]"),
       {c, "right: K is singular or flipped"});
  pair(camera_json("K", "[[2000, 0], [0, 2000, 600], [0, 0, 1]]"),
       {c, "right.K[0]: expected 3 numbers, got 2"});
  pair(camera_json("t", ""), {c, "right: missing the key \"t\""});
  write_text(cams, fmt::format("{{\"left\": {}}}", camera_json()));
  expect_bad_input([&] { read_camera_pair_file(cams); }, {c, "missing the key \"right\""});
  write_text(cams, camera_json());
  expect_bad_input([&] { read_camera_pair_file(cams); }, {c, "unknown keys", "left, right"});
}

TEST(CameraFile, RefusesToWriteACameraItCouldNotRead) {
  TempDir dir;
  Camera c = awkward_camera(0.2);
  c.R.row(0) *= -1;  // a reflection
  AtomicOutput out(dir / "bad.json", {});
  expect_bad_input([&] { write_camera_file(out, c); }, {"bad.json", "reflection"});
}

}  // namespace
}  // namespace crease
