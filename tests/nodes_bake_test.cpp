// SPDX-License-Identifier: Apache-2.0
// Baking camera-space maps into UV/tangent space and back. Truth: a flat square whose tangent
// frame is the camera's axes, analytic frames of the generated surfaces (finite differences of
// their parametrisations), visibility worked out with rays against planes and spheres, distances
// counted texel by texel for the padding, and the map itself for the round trip.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "nodes/error.h"
#include "nodes/image/image.h"
#include "nodes/mesh/bake.h"
#include "nodes/mesh/uv_layout.h"
#include "nodes/mesh/uv_padding.h"
#include "tests/synthetic_meshes.h"

namespace crease {
namespace {

using PixelFn = std::function<Eigen::Vector4d(double x, double y)>;

/// An RGBA image of `camera`'s size, pixel (i, j) = fn at its centre.
Image camera_image(const Camera& camera, const PixelFn& fn) {
  Image image(Rect::from_size(camera.width, camera.height), 4);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector4d v = fn(x + 0.5, y + 0.5);
      for (int c = 0; c < 4; ++c) image.at(x, y, c) = float(v[c]);
    }
  return image;
}

Image constant_map(const Camera& camera, const Eigen::Vector3d& v) {
  return camera_image(camera,
                      [&](double, double) { return Eigen::Vector4d(v.x(), v.y(), v.z(), 1); });
}

Image bake(const BakeScene& scene, const ConstImageView& map, const BakeOptions& options = {}) {
  Image uv(Rect::from_size(scene.uv_size(), scene.uv_size()), 4);
  bake_to_uv(uv, map, scene, uv.bounds(), options);
  return uv;
}

Eigen::Vector3d rgb(const Image& image, int x, int y) {
  return {image.at(x, y, 0), image.at(x, y, 1), image.at(x, y, 2)};
}

bool same_bits(const Image& a, const Image& b) {
  return a.bounds() == b.bounds() && a.channels() == b.channels() &&
         std::memcmp(a.data(), b.data(), std::size_t(a.bounds().area()) * 4 * sizeof(float)) == 0;
}

Mesh square(double half, double z, const Eigen::Vector2d& uv0, const Eigen::Vector2d& uv1,
            int n = 4) {
  return test::grid_mesh(
      [=](const Eigen::Vector2d& uv) {
        return Eigen::Vector3d(half * (2 * uv.x() - 1), half * (2 * uv.y() - 1), z);
      },
      n, uv0, uv1);
}

const Camera kFront = look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 40, 96, 96);

TEST(Bake, FlatSquareFacingTheCameraKeepsTheVector) {
  // T = +x, B = +y, N = +z are the image-vector axes of a camera on +z with +y up.
  const BakeScene scene(square(1, 0, {0, 0}, {1, 1}), kFront, 32, "square");
  const Eigen::Vector3d v(0.1, -0.2, 0.3);
  const Image uv = bake(scene, constant_map(kFront, v));
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) {
      ASSERT_EQ(uv.at(i, j, 3), 1.0f) << i << "," << j;
      EXPECT_NEAR((rgb(uv, i, j) - v).norm(), 0, 1e-6) << i << "," << j;
    }
}

TEST(Bake, TexelsFollowTheLayoutConvention) {
  // The map's left half holds one vector, the right half another; the square's u runs with x, v
  // with y, so texel columns follow image columns and texel row 0 (v = 1) is the top.
  const BakeScene scene(square(1, 0, {0, 0}, {1, 1}), kFront, 16, "square");
  const Image map = camera_image(kFront, [](double x, double y) {
    return Eigen::Vector4d(x < 48 ? 1 : 0, y < 48 ? 1 : 0, 0, 1);
  });
  const Image uv = bake(scene, map);
  EXPECT_NEAR(uv.at(2, 2, 0), 1, 1e-6);   // left
  EXPECT_NEAR(uv.at(13, 2, 0), 0, 1e-6);  // right
  EXPECT_NEAR(uv.at(2, 2, 1), 1, 1e-6);   // top row: the image's top
  EXPECT_NEAR(uv.at(2, 13, 1), 0, 1e-6);  // bottom
  EXPECT_EQ(texel_centre_uv(0, 0, 16), Eigen::Vector2d(0.5 / 16, 1 - 0.5 / 16));
  EXPECT_EQ(uv_to_texel(texel_centre_uv(3, 7, 16), 16), Eigen::Vector2d(3.5, 7.5));
}

/// The analytic tangent frame of the face patch at `uv`, by finite differences.
TangentFrame analytic_face_frame(const Eigen::Vector2d& uv) {
  const double h = 1e-6;
  const Eigen::Vector3d du = (test::face_point(uv + Eigen::Vector2d(h, 0)) -
                              test::face_point(uv - Eigen::Vector2d(h, 0))) /
                             (2 * h);
  const Eigen::Vector3d dv = (test::face_point(uv + Eigen::Vector2d(0, h)) -
                              test::face_point(uv - Eigen::Vector2d(0, h))) /
                             (2 * h);
  TangentFrame f;
  f.normal = du.cross(dv).normalized();
  f.tangent = (du - f.normal * f.normal.dot(du)).normalized();
  f.bitangent = f.normal.cross(f.tangent);
  return f;
}

TEST(Bake, ConstantWorldVectorLandsInTheAnalyticTangentFrame) {
  const Camera camera = look_at({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 30, 128, 128);
  const BakeScene scene(test::grid_mesh(test::face_point, 64), camera, 128, "face");
  const Eigen::Vector3d w = Eigen::Vector3d(0.3, -0.5, 0.8);
  const Image uv = bake(scene, constant_map(camera, camera.image_vector_from_world(w)));
  int seen = 0;
  double worst = 0;
  for (int j = 0; j < 128; ++j)
    for (int i = 0; i < 128; ++i) {
      if (uv.at(i, j, 3) == 0) continue;
      ++seen;
      EXPECT_FLOAT_EQ(uv.at(i, j, 3), 1.0f);
      const Eigen::Vector3d truth = analytic_face_frame(texel_centre_uv(i, j, 128)).to_tangent(w);
      worst = std::max(worst, (rgb(uv, i, j) - truth).norm());
    }
  EXPECT_EQ(seen, 128 * 128) << "the patch faces the camera everywhere";
  // The mesh's interpolated frame is within about 1.5° of the analytic one (|w| ≈ 1).
  EXPECT_LT(worst, 0.03);
}

TEST(Bake, SeenExactlyWhereTheSphereFacesTheCamera) {
  const double radius = 1;
  const Camera camera = look_at({0.5, 0.8, 4}, {0, 0, 0}, {0, 1, 0}, 40, 128, 128);
  const BakeScene scene(test::uv_sphere(radius, 32, 64), camera, 128, "sphere");
  const Image uv = bake(scene, constant_map(camera, {0, 0, 1}));
  int seen = 0, checked = 0;
  for (int j = 0; j < 128; ++j)
    for (int i = 0; i < 128; ++i) {
      const Eigen::Vector3d p = test::sphere_point(texel_centre_uv(i, j, 128), radius);
      const double facing = p.normalized().dot((camera.centre() - p).normalized());
      // The tessellation moves normals by well under a degree: leave a margin about 0.2.
      if (std::abs(facing - 0.2) < 0.03) continue;
      ++checked;
      const bool expected = facing > 0.2;
      EXPECT_EQ(uv.at(i, j, 3) > 0, expected) << i << "," << j << " facing " << facing;
      seen += expected;
      // Seen texels are not occluded by their own surface: full weight.
      if (expected) {
        EXPECT_FLOAT_EQ(uv.at(i, j, 3), 1.0f) << i << "," << j;
      }
    }
  EXPECT_GT(seen, 2000) << "of " << checked;
}

TEST(Bake, OccludedTexelsGetZeroAlpha) {
  // A small square at z = 1 in front of a large one at z = 0, islands side by side in UV.
  Mesh scene_mesh = square(1, 0, {0, 0}, {0.5, 1}, 8);
  test::append_mesh(scene_mesh, square(0.3, 1, {0.5, 0}, {1, 1}, 4));
  const BakeScene scene(scene_mesh, kFront, 64, "squares");
  const Image uv = bake(scene, constant_map(kFront, {0, 0, 1}));
  int hidden = 0, visible = 0;
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i) {
      const Eigen::Vector2d t = texel_centre_uv(i, j, 64);
      if (i >= 32) {
        EXPECT_EQ(uv.at(i, j, 3), 1.0f) << "front square " << i << "," << j;
        continue;
      }
      // The back point X = (2u' − 1, 2v − 1, 0) with u' = 2u; the ray to the camera at z = 5
      // crosses z = 1 at 0.8 X, hidden when inside the front square |.| < 0.3.
      const Eigen::Vector2d x(2 * (2 * t.x()) - 1, 2 * t.y() - 1);
      const double reach = 0.8 * x.cwiseAbs().maxCoeff();
      if (std::abs(reach - 0.3) < 0.06) continue;  // a texel's width from the shadow's edge
      const bool occluded = reach < 0.3;
      EXPECT_EQ(uv.at(i, j, 3), occluded ? 0.0f : 1.0f) << i << "," << j;
      (occluded ? hidden : visible)++;
    }
  EXPECT_GT(hidden, 20);
  EXPECT_GT(visible, 200);
}

TEST(DepthBuffer, SeesTheNearestSurfaceAtItsDepth) {
  Mesh scene_mesh = square(1, 0, {0, 0}, {0.5, 1}, 8);
  test::append_mesh(scene_mesh, square(0.3, 1, {0.5, 0}, {1, 1}, 4));
  const BakeScene scene(scene_mesh, kFront, 8, "squares");
  const DepthBuffer& depth = scene.depth();
  const int back_triangles = 8 * 8 * 2;
  const int centre = depth.triangle(48, 48);
  ASSERT_GE(centre, back_triangles) << "the front square is seen at the centre";
  EXPECT_NEAR(depth.intersect(centre, {48.5, 48.5}).depth, 4, 1e-12);
  const int corner = depth.triangle(25, 25);
  ASSERT_GE(corner, 0);
  ASSERT_LT(corner, back_triangles);
  const DepthBuffer::RayHit hit = depth.intersect(corner, {25.5, 25.5});
  EXPECT_NEAR(hit.depth, 5, 1e-12);
  EXPECT_NEAR(hit.barycentric.sum(), 1, 1e-12);
  EXPECT_GE(hit.barycentric.minCoeff(), -1e-9);
  EXPECT_EQ(depth.triangle(1, 1), -1) << "nothing is seen in the image's corner";
  // A point behind the front square is not seen; one beside it is.
  EXPECT_FALSE(depth.sees({0.1, 0.1, 0}, 1e-3));
  EXPECT_TRUE(depth.sees({0.8, 0.1, 0}, 1e-3));
}

TEST(Bake, RoundTripReproducesTheMapAwayFromSilhouettes) {
  // An oblique view of the face patch: the nose hides part of a cheek and the sides slope away.
  const Camera camera = look_at({0.9, 0.3, 2.2}, {0, 0, 0.2}, {0, 1, 0}, 35, 160, 160);
  const BakeScene scene(test::grid_mesh(test::face_point, 96), camera, 320, "face");
  const Image map = camera_image(camera, [](double x, double y) {
    return Eigen::Vector4d(0.2 * std::sin(x / 13), 0.15 * std::cos(y / 11),
                           0.1 * std::sin((x + y) / 17), 1);
  });
  const Image uv = bake(scene, map);
  Image padded(uv.bounds(), 4);
  pad_uv_islands(padded, uv, uv.bounds(), {4});
  Image back(map.bounds(), 4);
  bake_to_camera(back, padded, scene, back.bounds());

  // Compare where the whole 5 × 5 neighbourhood came back with full weight: away from the
  // silhouette and the nose's occlusion edge, where a texel's footprint straddles both sides.
  double sum = 0, worst = 0;
  int compared = 0, seen = 0;
  for (int y = 2; y < camera.height - 2; ++y)
    for (int x = 2; x < camera.width - 2; ++x) {
      seen += back.at(x, y, 3) > 0;
      if (!test::full_weight_around(back, x, y, 2)) continue;
      const double e = (rgb(back, x, y) - rgb(map, x, y)).norm();
      sum += e;
      worst = std::max(worst, e);
      ++compared;
    }
  const double mean = sum / compared;
  std::printf("round trip over %d pixels (%d seen): mean error %.3g, max %.3g (amplitude 0.2)\n",
              compared, seen, mean, worst);
  EXPECT_GT(compared, seen / 2);
  // Measured: mean 8e-5, max 6e-4 (two bilinear resamplings of a smooth field).
  EXPECT_LT(mean, 3e-4);
  EXPECT_LT(worst, 2e-3);
}

TEST(Bake, SameBitsForAnyThreadCountAndTiling) {
  const Camera camera = look_at({0.9, 0.3, 2.2}, {0, 0, 0.2}, {0, 1, 0}, 35, 90, 70);
  const BakeScene scene(test::grid_mesh(test::face_point, 40), camera, 100, "face");
  const Image map = camera_image(camera, [](double x, double y) {
    return Eigen::Vector4d(std::sin(x / 7), std::cos(y / 5), 0.3,
                           (int(x) * 7 + int(y)) % 13 ? 1 : 0);
  });
  auto whole = [&](int threads) {
    Image uv(Rect::from_size(100, 100), 4), back(map.bounds(), 4);
    tbb::task_arena(threads).execute([&] {
      bake_to_uv(uv, map, scene, uv.bounds());
      bake_to_camera(back, uv, scene, back.bounds());
    });
    return std::pair<Image, Image>(std::move(uv), std::move(back));
  };
  const auto [uv1, back1] = whole(1);
  const auto [uv2, back2] = whole(2);
  EXPECT_TRUE(same_bits(uv1, uv2));
  EXPECT_TRUE(same_bits(back1, back2));
  Image tiled(uv1.bounds(), 4);
  for (int y = 0; y < 100; y += 23)
    for (int x = 0; x < 100; x += 37)
      bake_to_uv(tiled, map, scene, intersect(Rect{x, y, x + 37, y + 23}, tiled.bounds()));
  EXPECT_TRUE(same_bits(uv1, tiled));
  // The soft validity comes through: some texels straddle an invalid pixel.
  int soft = 0;
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i) soft += uv1.at(i, j, 3) > 0 && uv1.at(i, j, 3) < 1;
  EXPECT_GT(soft, 0);
}

TEST(Bake, RejectsUnusableInputs) {
  Mesh no_uvs = square(1, 0, {0, 0}, {1, 1});
  no_uvs.uvs.clear();
  no_uvs.uv_indices.clear();
  try {
    BakeScene scene(no_uvs, kFront, 16, "plain.obj");
    ADD_FAILURE() << "a mesh without UVs was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("plain.obj"), std::string::npos) << e.what();
  }
  const BakeScene scene(square(1, 0, {0, 0}, {1, 1}), kFront, 16, "square");
  Image uv(Rect::from_size(20, 20), 4);
  const Image map = constant_map(kFront, {0, 0, 1});
  EXPECT_THROW(bake_to_uv(uv, map, scene, uv.bounds()), Error) << "outside the 16x16 layout";
  Image rgb_only(map.bounds(), 3);
  EXPECT_THROW(bake_to_uv(uv, rgb_only, scene, Rect::from_size(16, 16)), Error);
  Image back(map.bounds(), 4);
  EXPECT_THROW(bake_to_camera(back, Image(Rect::from_size(16, 8), 4), scene, back.bounds()), Error)
      << "a UV map is square";
}

/// Chebyshev distance from (x, y) to the nearest texel with A > 0, by brute force.
int distance_to_measured(const Image& image, int x, int y) {
  int best = 1 << 20;
  for (int j = image.bounds().y0; j < image.bounds().y1; ++j)
    for (int i = image.bounds().x0; i < image.bounds().x1; ++i)
      if (image.at(i, j, 3) > 0) best = std::min(best, std::max(std::abs(i - x), std::abs(j - y)));
  return best;
}

TEST(UvPadding, FillsARingAroundIslandsWithoutTouchingMeasuredTexels) {
  // Two islands: a disk of one vector and an L-shape of another, far enough apart not to meet.
  Image map(Rect::from_size(48, 40), 4);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 48; ++x) {
      float* p = map.pixel(x, y);
      if ((x - 12) * (x - 12) + (y - 14) * (y - 14) < 36) {
        p[0] = 0.25f, p[1] = -0.5f, p[2] = 0.75f, p[3] = 1;
      } else if ((x >= 32 && x < 36 && y >= 10 && y < 30) ||
                 (x >= 32 && x < 44 && y >= 26 && y < 30)) {
        p[0] = -1, p[1] = 0.125f, p[2] = 2, p[3] = 0.5f;
      }
    }
  const int rings = 4;
  Image padded(map.bounds(), 4);
  pad_uv_islands(padded, map, map.bounds(), {rings});
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 48; ++x) {
      const float* p = padded.pixel(x, y);
      if (map.at(x, y, 3) > 0) {
        EXPECT_EQ(std::memcmp(p, map.pixel(x, y), 4 * sizeof(float)), 0) << x << "," << y;
        continue;
      }
      EXPECT_EQ(p[3], 0.0f) << "padding keeps A = 0";
      const int d = distance_to_measured(map, x, y);
      const Eigen::Vector3d v(p[0], p[1], p[2]);
      if (d > rings) {
        EXPECT_EQ(v, Eigen::Vector3d::Zero()) << x << "," << y << " is " << d << " away";
      } else {
        // Each island's ring holds its own constant vector, exactly (the mean of equal values).
        const Eigen::Vector3d disk(0.25, -0.5, 0.75), ell(-1, 0.125, 2);
        EXPECT_TRUE(v == disk || v == ell) << x << "," << y << ": " << v.transpose();
      }
    }
  // Tiles and a single thread give the same bits.
  Image tiled(map.bounds(), 4);
  tbb::task_arena(1).execute([&] {
    for (int y = 0; y < 40; y += 9)
      for (int x = 0; x < 48; x += 11)
        pad_uv_islands(tiled, map, intersect(Rect{x, y, x + 11, y + 9}, map.bounds()), {rings});
  });
  EXPECT_TRUE(same_bits(padded, tiled));
}

TEST(UvPadding, RingTexelsAverageTheirFilledNeighbours) {
  Image map(Rect::from_size(5, 3), 4);
  map.at(1, 1, 0) = 1, map.at(1, 1, 3) = 1;
  map.at(3, 1, 0) = 4, map.at(3, 1, 3) = 1;
  Image padded(map.bounds(), 4);
  pad_uv_islands(padded, map, map.bounds(), {1});
  EXPECT_EQ(padded.at(2, 1, 0), 2.5f);  // between both
  EXPECT_EQ(padded.at(0, 0, 0), 1.0f);  // beside the first only
  EXPECT_EQ(padded.at(4, 2, 0), 4.0f);
  Image copy(map.bounds(), 4);
  pad_uv_islands(copy, map, map.bounds(), {0});
  EXPECT_TRUE(same_bits(copy, map));
}

}  // namespace
}  // namespace crease
