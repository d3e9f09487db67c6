// SPDX-License-Identifier: Apache-2.0
// `crease fit` and `crease bake` as users and scripts see them: round trips through the files
// (checked against the markers, against the map itself and against the nodes called directly)
// and bad input (exit 2, a message naming the file and the line, nothing written).
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/atomic_output.h"
#include "io/camera_file.h"
#include "io/image_file.h"
#include "io/marker_file.h"
#include "io/mesh_file.h"
#include "nodes/mesh/bake.h"
#include "nodes/mesh/uv_padding.h"
#include "tests/cli_run.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::run_crease;
using test::RunResult;
using test::TempDir;
using test::write_mesh;

fs::path write_camera(const fs::path& path, const Camera& camera) {
  AtomicOutput out(path, {});
  write_camera_file(out, camera);
  return path;
}

/// Runs a command expected to fail as bad input: exit 2, stderr naming `file` and saying
/// `problem`, and no output written.
void expect_bad_input(const std::vector<std::string>& args, const std::string& file,
                      const std::string& problem, const fs::path& output) {
  const RunResult r = run_crease(args);
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find(file), std::string::npos) << "stderr should name " << file << "\n" << r;
  EXPECT_NE(r.err.find(problem), std::string::npos) << "stderr should say " << problem << "\n" << r;
  EXPECT_FALSE(fs::exists(output)) << output;
}

// ---------------------------------------------------------------------------------------------
// fit

/// The markers: the sphere bulged and posed (rotation, scale 1.5, shift).
Eigen::Vector3d marker_for(const Eigen::Vector3d& x) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(-0.3, Eigen::Vector3d(0, 1, 0.2).normalized()).toRotationMatrix();
  return 1.5 * R * (x * (1 + 0.1 * x.y() * x.y())) + Eigen::Vector3d(0.2, 1, -4);
}

struct FitFiles {
  fs::path mesh, landmarks, markers, output;
  Mesh generic;
  Markers targets;
};

FitFiles fit_files(const TempDir& dir) {
  FitFiles f;
  f.generic = test::uv_sphere(1, 16, 32);
  f.mesh = write_mesh(dir / "generic.obj", f.generic);
  std::string json = "{\"ghost\": 3";
  for (int v = 5; v < f.generic.vertex_count(); v += 41) {
    json += fmt::format(", \"m{}\": {}", v, v);
    f.targets.names.push_back(fmt::format("m{}", v));
  }
  json += "}";
  f.landmarks = test::write_text(dir / "landmarks.json", json);
  f.targets.names.push_back("unused");
  f.targets.positions.resize(Eigen::Index(f.targets.names.size()), 3);
  for (std::size_t i = 0; i + 1 < f.targets.names.size(); ++i) {
    const int v = std::stoi(f.targets.names[i].substr(1));
    f.targets.positions.row(Eigen::Index(i)) =
        marker_for(f.generic.positions[std::size_t(v)]).transpose();
  }
  f.targets.positions.row(f.targets.positions.rows() - 1) = Eigen::RowVector3d(9, 9, 9);
  {
    AtomicOutput out(dir / "markers.csv", {});
    write_marker_file(out, f.targets);
  }
  f.markers = dir / "markers.csv";
  f.output = dir / "fitted.obj";
  return f;
}

TEST(CliFit, PutsTheLandmarksOnTheMarkersAndReports) {
  TempDir dir;
  const FitFiles f = fit_files(dir);
  const RunResult r = run_crease({"-q", "fit", f.mesh.string(), f.landmarks.string(),
                                  f.markers.string(), "-o", f.output.string()});
  ASSERT_EQ(r.code, 0) << r;
  const Mesh fitted = read_mesh_file(f.output);
  for (std::size_t i = 0; i + 1 < f.targets.names.size(); ++i) {
    const int v = std::stoi(f.targets.names[i].substr(1));
    EXPECT_LT(
        (fitted.positions[std::size_t(v)] - f.targets.positions.row(Eigen::Index(i)).transpose())
            .norm(),
        1e-6)
        << f.targets.names[i];
  }
  EXPECT_EQ(fitted.uvs, f.generic.uvs);
  EXPECT_EQ(fitted.face_sizes, f.generic.face_sizes);
  EXPECT_EQ(fitted.position_indices, f.generic.position_indices);
  EXPECT_EQ(fitted.uv_indices, f.generic.uv_indices);
  EXPECT_NE(r.err.find("flipped triangles: 0 of"), std::string::npos) << r;
  EXPECT_NE(r.err.find("landmarks without a marker in " + f.markers.string() + ", not used: ghost"),
            std::string::npos)
      << r;
}

TEST(CliFit, BadInputNamesTheFile) {
  TempDir dir;
  const FitFiles f = fit_files(dir);
  const std::string out = f.output.string();
  const fs::path three =
      test::write_text(dir / "three.json", R"({"m5": 5, "m46": 46, "m87": 87, "x": 1})");
  expect_bad_input({"fit", f.mesh.string(), three.string(), f.markers.string(), "-o", out},
                   f.markers.string(), "only 3 of the 4 landmarks in " + three.string(), f.output);
  const fs::path far = test::write_text(dir / "far.json", R"({"m5": 5, "m46": 100000})");
  expect_bad_input({"fit", f.mesh.string(), far.string(), f.markers.string(), "-o", out},
                   far.string() + ": m46: vertex 100000 is out of range", f.mesh.string(),
                   f.output);
  std::string text;
  {
    std::ifstream in(f.mesh);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t last_face = text.rfind("\nf ");
  const fs::path cut = test::write_text(dir / "cut.obj", text.substr(0, last_face + 5));
  const long line = 2 + std::count(text.begin(), text.begin() + long(last_face), '\n');
  expect_bad_input({"fit", cut.string(), f.landmarks.string(), f.markers.string(), "-o", out},
                   fmt::format("{}:{}: ", cut.string(), line),
                   "a face (f) needs at least 3 corners", f.output);
  const fs::path flat = test::write_text(dir / "flat.csv", "name,x,y\nm5,1,2\n");
  expect_bad_input({"fit", f.mesh.string(), f.landmarks.string(), flat.string(), "-o", out},
                   flat.string(), "the fit needs 3D markers", f.output);
}

// ---------------------------------------------------------------------------------------------
// bake

const Camera kCamera = look_at({0.6, 0.2, 2.4}, {0, 0, 0.2}, {0, 1, 0}, 35, 120, 100);

Image analytic_map() {
  Image map(Rect::from_size(kCamera.width, kCamera.height), 4);
  for (int y = 0; y < kCamera.height; ++y)
    for (int x = 0; x < kCamera.width; ++x) {
      float* p = map.pixel(x, y);
      p[0] = float(0.2 * std::sin(x / 9.0));
      p[1] = float(0.15 * std::cos(y / 8.0));
      p[2] = float(0.1 * std::sin((x + y) / 12.0));
      p[3] = 1;
    }
  return map;
}

struct BakeFiles {
  fs::path mesh, camera, map;
};

BakeFiles bake_files(const TempDir& dir) {
  return {write_mesh(dir / "face.obj", test::grid_mesh(test::face_point, 48)),
          write_camera(dir / "camera.json", kCamera),
          test::write_rgba_exr(dir / "diff.exr", analytic_map())};
}

TEST(CliBake, RoundTripThroughFilesMatchesTheNodesAndTheMap) {
  TempDir dir;
  const BakeFiles f = bake_files(dir);
  const fs::path uv = dir / "diff_uv.exr", back = dir / "back.exr";
  RunResult r =
      run_crease({"-q", "bake", f.mesh.string(), f.map.string(), "--camera", f.camera.string(),
                  "--size", "200", "-o", uv.string(), "--padding", "3"});
  ASSERT_EQ(r.code, 0) << r;
  r = run_crease({"-q", "bake", "--inverse", f.mesh.string(), uv.string(), "--camera",
                  f.camera.string(), "-o", back.string()});
  ASSERT_EQ(r.code, 0) << r;

  // The command writes what the nodes compute.
  const ImageFile baked = read_image(uv);
  ASSERT_EQ(baked.pixels.bounds(), Rect::from_size(200, 200));
  EXPECT_EQ(baked.header.display_window, Rect::from_size(200, 200));
  const BakeScene scene(read_mesh_file(f.mesh), kCamera, 200, "face.obj");
  Image direct(Rect::from_size(200, 200), 4), padded(direct.bounds(), 4);
  const Image map = analytic_map();
  bake_to_uv(direct, map, scene, direct.bounds());
  pad_uv_islands(padded, direct, direct.bounds(), {3});
  EXPECT_EQ(std::memcmp(padded.data(), baked.pixels.data(), 200 * 200 * 4 * sizeof(float)), 0);

  // Back in the camera, the map returns where the surface is seen away from its outline.
  const ImageFile returned = read_image(back);
  ASSERT_EQ(returned.pixels.bounds(), map.bounds());
  double sum = 0;
  int compared = 0;
  for (int y = 2; y < kCamera.height - 2; ++y)
    for (int x = 2; x < kCamera.width - 2; ++x) {
      bool interior = true;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx)
          interior &= returned.pixels.at(x + dx, y + dy, 3) >= 0.999f;
      if (!interior) continue;
      ++compared;
      for (int c = 0; c < 3; ++c) sum += std::abs(returned.pixels.at(x, y, c) - map.at(x, y, c));
    }
  EXPECT_GT(compared, 2000);
  EXPECT_LT(sum / (3 * compared), 3e-4);
}

TEST(CliBake, BadInputNamesTheFileAndTheLine) {
  TempDir dir;
  const BakeFiles f = bake_files(dir);
  const fs::path out = dir / "out.exr";
  auto bake = [&](const fs::path& mesh, const fs::path& map) {
    return std::vector<std::string>{
        "bake",   mesh.string(), map.string(), "--camera",  f.camera.string(),
        "--size", "64",          "-o",         out.string()};
  };
  Mesh plain = test::grid_mesh(test::face_point, 4);
  plain.uvs.clear();
  plain.uv_indices.clear();
  const fs::path no_uvs = write_mesh(dir / "no_uvs.obj", plain);
  expect_bad_input(bake(no_uvs, f.map), no_uvs.string(), "has no texture coordinates", out);

  const fs::path range = test::write_text(
      dir / "range.obj",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 2/2 4/3\n");
  expect_bad_input(bake(range, f.map),
                   range.string() + ":8: ", "the vertex index 4 is out of range", out);
  const fs::path truncated = test::write_text(dir / "truncated.obj", "v 0 0 0\nv 1 0 0\nv 0 1");
  expect_bad_input(bake(truncated, f.map), truncated.string() + ":3: ", "has 2 numbers", out);

  Image small(Rect::from_size(50, 50), 4, 1.0f);
  const fs::path wrong_size = test::write_rgba_exr(dir / "small.exr", small);
  expect_bad_input(bake(f.mesh, wrong_size), wrong_size.string(), "describes a 120x100 image", out);

  RunResult r = run_crease({"bake", "--inverse", f.mesh.string(), f.map.string(), "--camera",
                            f.camera.string(), "--size", "64", "-o", out.string()});
  EXPECT_EQ(r.code, 2) << r;
  r = run_crease(
      {"bake", f.mesh.string(), f.map.string(), "--camera", f.camera.string(), "-o", out.string()});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("--size"), std::string::npos) << r;
  expect_bad_input({"bake", "--inverse", f.mesh.string(), f.map.string(), "--camera",
                    f.camera.string(), "-o", out.string()},
                   f.map.string(), "a UV map is square", out);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace crease
