// SPDX-License-Identifier: Apache-2.0
// `crease render` relighting a refined face with a detail map under every light type: the
// sample capture's generic face (128² quads, Catmull-Clark level 1), skin with
// its subsurface walk (red going five times as far as blue), and a difference map that is zero on
// the face's left half (u < 1/2) and a constant tilt toward +u on its right half. Rendered with and
// without the map under each light, the shading normals must be unchanged on the left and turned by
// the map's angle on the right, and a light from the right must brighten the right half, where the
// map turns the skin toward it.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/image_file.h"
#include "sample/face_model.h"
#include "tests/cli_run.h"
#include "tests/test_files.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;

constexpr int kSize = 48;      // pixels; the camera looks down −z at x = 0, the face's middle
constexpr double kTilt = 0.3;  // the map's D = (0.3, 0, 0): atan 0.3 = 16.70° toward +u
constexpr int kMargin = 2;     // pixels kept away from the middle column, where u crosses 1/2
const Eigen::Vector3d kToward(0.966, 0, 0.259);  // every light's direction: 75° off z toward +x

/// A four-channel EXR whose texel (x, y) is value(u, v) at its centre (u = (x + ½)/width).
template <class Value>
void write_map(const fs::path& path, int width, int height, Value&& value) {
  Image image(Rect::from_size(width, height), 4);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const Eigen::Vector4f v = value((x + 0.5) / width, (y + 0.5) / height);
      for (int c = 0; c < 4; ++c) image.at(x, y, c) = v[c];
    }
  test::write_rgba_exr(path, image);
}

/// A render's channels as read in this order (io's ReadOptions), whatever order the file keeps.
constexpr char kChannels[] = "R,G,B,A,N.x,N.y,N.z";
enum Channel { kR, kG, kB, kA, kN };

struct Render {
  Image pixels;
  float at(int x, int y, Channel c) const { return pixels.at(x, y, c); }
  Eigen::Vector3d normal(int x, int y) const {
    return Eigen::Vector3d(pixels.at(x, y, kN), pixels.at(x, y, kN + 1), pixels.at(x, y, kN + 2))
        .normalized();
  }
  /// The largest angle (degrees) between the normal at (x, y) and its four neighbours': how fast
  /// the surface turns there, per pixel.
  double turn(int x, int y) const {
    double worst = 0;
    for (const auto& [dx, dy] :
         {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      if (x + dx < 0 || y + dy < 0 || x + dx >= kSize || y + dy >= kSize) return 180;
      worst = std::max(worst,
                       std::acos(std::clamp(normal(x, y).dot(normal(x + dx, y + dy)), -1.0, 1.0)));
    }
    return worst * 180 / M_PI;
  }
};

class RelightFace : public ::testing::Test {
 protected:
  void SetUp() override {
    test::write_mesh(dir / "face.obj", sample::generic_face_mesh());
    write_map(dir / "detail.exr", 64, 8, [](double u, double) {
      return Eigen::Vector4f(u < 0.5 ? 0.0f : float(kTilt), 0, 0, 1);
    });
    // A lat-long sky, dark but for a disc of 15° about kToward (lights.h's axes: direction
    // (sin θ sin φ, cos θ, sin θ cos φ) at θ = π v, φ = 2π (u − ½)).
    write_map(dir / "sky.exr", 128, 64, [](double u, double v) {
      const double theta = M_PI * v, phi = 2 * M_PI * (u - 0.5);
      const Eigen::Vector3d d(std::sin(theta) * std::sin(phi), std::cos(theta),
                              std::sin(theta) * std::cos(phi));
      const float l = d.dot(kToward) > std::cos(15 * M_PI / 180) ? 40.0f : 0.02f;
      return Eigen::Vector4f(l, l, l, 1);
    });
  }

  /// Renders the face under `light` (JSON), with or without the detail map.
  Render render(const std::string& name, const std::string& light, bool detail) {
    const std::string maps =
        detail ? R"(, "maps": {"detail": {"file": "detail.exr", "mode": "add", "strength": 1}})"
               : "";
    const std::string scene = fmt::format(
        R"({{"camera": {{"eye": [0, 0, 600], "target": [0, 0, 0], "up": [0, 1, 0],
                         "fov_deg": 20, "width": {0}, "height": {0}}},
            "meshes": [{{"obj": "face.obj", "subdiv": {{"scheme": "catmark", "level": 1}},
                         "material": "skin"}}],
            "materials": {{"skin": {{"type": "skin", "albedo": [0.6, 0.4, 0.3],
                                     "mean_free_path": [1.5, 0.6, 0.3]{1}}}}},
            "lights": [{2}], "samples": 16, "max_depth": 3}})",
        kSize, maps, light);
    const std::string stem = name + (detail ? "_detail" : "_plain");
    test::write_text(dir / (stem + ".json"), scene);
    const test::RunResult r = test::run_crease({"render", (dir / (stem + ".json")).string(), "-o",
                                                (dir / (stem + ".exr")).string(), "--aov", "N"});
    EXPECT_EQ(r.code, 0) << r;
    return {read_image(dir / (stem + ".exr"), {kChannels, ""}).pixels};
  }

  /// Both renders of one light, and what the map must have done to them.
  void check(const std::string& name, const std::string& light, bool from_the_right) {
    SCOPED_TRACE(name);
    const Render plain = render(name, light, false), detail = render(name, light, true);
    int left = 0, right = 0;
    double plain_right = 0, detail_right = 0, worst_left = 0, worst_right = 0;
    const double tilt = std::atan(kTilt) * 180 / M_PI;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        for (const Render* r : {&plain, &detail})
          for (const Channel c : {kR, kG, kB})
            ASSERT_TRUE(std::isfinite(r->at(x, y, c)) && r->at(x, y, c) >= 0) << x << "," << y;
        // Whole-coverage pixels that face the camera, where the surface turns by less than 14°
        // from one pixel to the next (the cheeks, forehead, the nose's bridge): where it turns
        // faster (the nostrils, the mouth line, the chin's underside), a pixel's mean normal
        // over its samples, each turned by the map's angle about its own tangent, is not
        // turned by exactly that angle.
        if (plain.at(x, y, kA) < 1 || plain.normal(x, y).z() < 0.7 || plain.turn(x, y) > 14)
          continue;
        const double angle =
            std::acos(std::clamp(plain.normal(x, y).dot(detail.normal(x, y)), -1.0, 1.0)) * 180 /
            M_PI;
        if (x < kSize / 2 - kMargin) {
          ++left;
          worst_left = std::max(worst_left, angle);
        } else if (x >= kSize / 2 + kMargin) {
          ++right;
          worst_right = std::max(worst_right, std::abs(angle - tilt));
          plain_right += plain.at(x, y, kG);
          detail_right += detail.at(x, y, kG);
        }
      }
    EXPECT_GT(left, 200);
    EXPECT_GT(right, 200);
    EXPECT_LT(worst_left, 0.01) << "degrees the zero half of the map turned a normal";
    // Even there the mean of 16 normals, each turned about its own tangent, is the turned mean
    // only to second order in their spread within the pixel: 0.47° at worst (0.25° with
    // independent samples, which cluster more), against the map's 16.7°; a wrong axis, sign or
    // strength would be degrees off.
    EXPECT_LT(worst_right, 0.5) << "degrees off the map's " << tilt << "° turn";
    ASSERT_GT(plain_right, 0);
    std::printf("%s: %d + %d pixels, worst %.4f° and %.3f° off; right half %.3f times as bright\n",
                name.c_str(), left, right, worst_left, worst_right, detail_right / plain_right);
    if (from_the_right) {
      EXPECT_GT(detail_right / plain_right, 1.15);  // 1.03 when the walk's exit ignored the map
    }
  }

  test::TempDir dir;
};

TEST_F(RelightFace, Directional) {
  check("directional",
        fmt::format(
            R"({{"type": "directional", "direction": [{}, {}, {}], "irradiance": [3, 3, 3]}})",
            kToward.x(), kToward.y(), kToward.z()),
        true);
}

TEST_F(RelightFace, Sphere) {
  // E = π L (r/d)² = 3 at d = 1000 mm, r = 50 mm.
  const Eigen::Vector3d c = 1000 * kToward;
  check("sphere",
        fmt::format(R"({{"type": "sphere", "center": [{}, {}, {}], "radius": 50,
                         "radiance": [382, 382, 382]}})",
                    c.x(), c.y(), c.z()),
        true);
}

TEST_F(RelightFace, Rect) {
  // 100 mm square facing the face (edge_u × edge_v = −kToward): E ≈ L A / d² = 3.
  const Eigen::Vector3d c = 1000 * kToward, v = 100 * Eigen::Vector3d(kToward.z(), 0, -kToward.x());
  check("rect",
        fmt::format(R"({{"type": "rect", "center": [{}, {}, {}], "edge_u": [0, 100, 0],
                         "edge_v": [{}, {}, {}], "radiance": [300, 300, 300]}})",
                    c.x(), c.y(), c.z(), v.x(), v.y(), v.z()),
        true);
}

TEST_F(RelightFace, EnvironmentMap) {
  check("environment map", R"({"type": "environment", "map": "sky.exr"})", true);
}

TEST_F(RelightFace, UniformEnvironment) {
  // Light from everywhere: the map's turn shows in the normals, not as a brighter half.
  check("uniform environment", R"({"type": "environment", "color": [0.5, 0.5, 0.5]})", false);
}

}  // namespace
}  // namespace crease
