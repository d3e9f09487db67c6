// SPDX-License-Identifier: Apache-2.0
// The sample capture's invariants. Truth: the face's analytic surface, hand-drawn boxes around
// where each expression's wrinkles belong, the cameras' depth buffers for visibility, and a
// second generation of the capture for determinism.
#include "sample/sample_capture.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "io/colour.h"
#include "io/image_file.h"
#include "io/landmarks_file.h"
#include "io/mesh_file.h"
#include "nodes/error.h"
#include "nodes/mesh/depth_buffer.h"
#include "nodes/mesh/mesh_shading.h"
#include "nodes/mesh/uv_layout.h"
#include "sample/camera_noise.h"
#include "sample/capture_files.h"
#include "sample/capture_rig.h"
#include "sample/expressions.h"
#include "sample/face_model.h"
#include "tests/test_support.h"

namespace crease::sample {
namespace {

namespace fs = std::filesystem;

TEST(SampleFace, GenericMeshIsAQuadGridWithUvsInTheUnitSquare) {
  const Mesh mesh = generic_face_mesh();
  EXPECT_EQ(mesh_problem(mesh), "");
  EXPECT_EQ(mesh.face_count(), kFaceGrid * kFaceGrid);
  for (int size : mesh.face_sizes) EXPECT_EQ(size, 4);
  ASSERT_TRUE(mesh.has_uvs());
  for (const Eigen::Vector2d& uv : mesh.uvs) {
    EXPECT_GE(uv.minCoeff(), 0.0);
    EXPECT_LE(uv.maxCoeff(), 1.0);
  }
  // The UVs are the surface's parameters: every vertex is the surface at its UV.
  for (int v = 0; v < mesh.vertex_count(); v += 97)
    EXPECT_LT((mesh.positions[std::size_t(v)] - generic_face_point(vertex_uv(v))).norm(), 1e-12);
}

TEST(SampleFace, LandmarksAreDistinctVerticesOfTheMeshNearTheFacesMiddle) {
  const std::vector<FaceMarker> markers = face_markers();
  const Mesh mesh = generic_face_mesh();
  ASSERT_GE(markers.size(), 40u);
  std::set<int> vertices;
  std::set<std::string> names;
  int rigid = 0;
  for (const FaceMarker& m : markers) {
    ASSERT_GE(m.vertex, 0);
    ASSERT_LT(m.vertex, mesh.vertex_count());
    vertices.insert(m.vertex);
    names.insert(m.name);
    rigid += m.rigid;
    // On the face proper, not its rim: within the middle of the sheet.
    const Eigen::Vector2d uv = vertex_uv(m.vertex);
    EXPECT_GT(uv.minCoeff(), 0.1) << m.name;
    EXPECT_LT(uv.maxCoeff(), 0.9) << m.name;
  }
  EXPECT_EQ(vertices.size(), markers.size());
  EXPECT_EQ(names.size(), markers.size());
  EXPECT_GE(rigid, 3);  // enough to remove head motion
}

TEST(SampleFace, EveryMarkerIsSeenByBothSideCamerasInEveryExpression) {
  const CaptureRig rig = capture_rig(256);
  for (const SampleExpression& e : sample_expressions()) {
    const Mesh mesh = expression_mesh(e.z);
    const MeshShading shading(mesh, e.name);
    const std::vector<Eigen::Vector3d> normals = corner_normals(mesh, fan_triangles(mesh));
    for (const Camera* camera : {&rig.left, &rig.right}) {
      const DepthBuffer depth(shading, *camera);
      for (const FaceMarker& m : face_markers()) {
        const Eigen::Vector3d& p = mesh.positions[std::size_t(m.vertex)];
        EXPECT_TRUE(depth.sees(p, 1e-3)) << e.name << " " << m.name;
        // Facing the camera well enough for the dot to stay round (≥ 0.3: within ~72°).
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        for (int c = 0; c < mesh.corner_count(); ++c)
          if (mesh.position_indices[std::size_t(c)] == m.vertex) n = normals[std::size_t(c)];
        EXPECT_GT(n.dot((camera->centre() - p).normalized()), 0.3) << e.name << " " << m.name;
      }
    }
  }
}

TEST(SampleExpressions, RigidMarkersStayAndEachExpressionMovesTheFace) {
  for (const SampleExpression& e : sample_expressions()) {
    int moved = 0;
    for (const FaceMarker& m : face_markers()) {
      const double d = expression_displacement(e.z, face_plane_point(vertex_uv(m.vertex))).norm();
      if (m.rigid) {
        EXPECT_LT(d, 0.1) << e.name << " " << m.name;
      }
      moved += d > 1.0;
    }
    // The markers see every expression, and the neutral not at all.
    EXPECT_EQ(moved >= 4, !e.z.isZero()) << e.name << ": " << moved << " markers moved";
  }
}

// Face-plane boxes (mm) where each latent's wrinkles belong, drawn by hand: the forehead above
// the brows; between the brows; the nasolabial folds and the outer eye corners; the outer eye
// corners and below the eyes.
bool in_region(int k, const Eigen::Vector2d& xy) {
  const double x = std::abs(xy.x()), y = xy.y();
  const bool crows = x > 38 && x < 72 && y > 4 && y < 42;
  switch (k) {
    case 0:
      return y > 44 && y < 88;
    case 1:
      return x < 22 && y > 28 && y < 60;
    case 2:
      return (x > 6 && x < 44 && y > -60 && y < -6) || crows;
    default:
      return crows || (x > 12 && x < 50 && y > -2 && y < 18);
  }
}

TEST(SampleExpressions, EachExpressionsDetailIsInItsRegion) {
  const int size = 128;
  for (int k = 0; k < kLatentCount; ++k) {
    const Image d = detail_map(Latent::Unit(k), size);
    double inside = 0, total = 0, largest = 0;
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        const double e = Eigen::Vector3d(d.at(i, j, 0), d.at(i, j, 1), d.at(i, j, 2)).squaredNorm();
        total += e;
        largest = std::max(largest, e);
        if (in_region(k, face_plane_point(texel_centre_uv(i, j, size)))) inside += e;
        EXPECT_EQ(d.at(i, j, 3), 1.0f);
      }
    EXPECT_GT(inside, 0.98 * total) << latent_names()[std::size_t(k)];
    // Wrinkles, not a ripple: the normal turns by more than 10° somewhere.
    EXPECT_GT(std::sqrt(largest), 2 * std::sin(10 * std::numbers::pi / 360))
        << latent_names()[std::size_t(k)];
  }
  // The neutral has no detail.
  const Image neutral = detail_map(Latent::Zero(), 32);
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(neutral.at(i, j, c), 0.0f);
}

TEST(SampleExpressions, DetailFollowsTheLatentsLinearly) {
  // The held-out expression's detail is the latent-weighted sum of the examples' to within the
  // normalisation of the normals: what lets a blend of the examples synthesize it.
  const int size = 96;
  Latent z;
  int held_out = 0;
  for (const SampleExpression& e : sample_expressions())
    if (e.role == ExpressionRole::HeldOut) {
      z = e.z;
      ++held_out;
    }
  ASSERT_EQ(held_out, 1);
  EXPECT_GT((z.array() > 0).count(), 1);  // a mix, not one of the examples
  const Image mixed = detail_map(z, size);
  std::vector<Image> examples;
  for (int k = 0; k < kLatentCount; ++k) examples.push_back(detail_map(Latent::Unit(k), size));
  double worst = 0;
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      Eigen::Vector3d blend(0, 0, 1), truth(0, 0, 1);
      for (int c = 0; c < 3; ++c) {
        truth[c] += mixed.at(i, j, c);
        for (int k = 0; k < kLatentCount; ++k)
          blend[c] += z[k] * examples[std::size_t(k)].at(i, j, c);
      }
      worst = std::max(worst, std::acos(std::min(1.0, blend.normalized().dot(truth.normalized()))));
    }
  EXPECT_LT(worst * 180 / std::numbers::pi, 2.0);
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Images are compared by their channels and pixels: the files also hold the time they were
// written.
bool same_content(const fs::path& a, const fs::path& b) {
  const std::string ext = a.extension().string();
  if (ext != ".exr" && ext != ".png") return file_bytes(a) == file_bytes(b);
  const ImageFile x = read_image(a), y = read_image(b);
  return x.header.channel_names == y.header.channel_names &&
         x.pixels.bounds() == y.pixels.bounds() && x.pixels.channels() == y.pixels.channels() &&
         std::equal(x.pixels.data(), x.pixels.data() + x.pixels.size(), y.pixels.data());
}

TEST(SampleCapture, WritesTheSameFilesTwiceAndTheyReadBack) {
  test::TempDir dir;
  SampleCaptureOptions options;
  options.photo_size = 64;
  options.uv_size = 32;
  options.samples = 1;
  int steps[2] = {0, 0};
  for (int run = 0; run < 2; ++run) {
    fs::create_directories(dir / std::to_string(run));
    write_sample_capture(dir / std::to_string(run), options, "sample_capture_test",
                         [&](const std::string&) { ++steps[run]; });
    EXPECT_EQ(steps[run], sample_capture_steps());
  }
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir / "0")) {
    if (!entry.is_regular_file()) continue;
    const fs::path other = dir / "1" / fs::relative(entry.path(), dir / "0");
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_TRUE(same_content(entry.path(), other)) << entry.path();
    ++compared;
  }
  EXPECT_GT(compared, 30);
  const fs::path capture = dir / "0";
  // The mesh and landmarks read back as what the generator made; photos have the size asked.
  const Mesh generic = read_mesh_file(capture / files::kGeneric);
  EXPECT_EQ(generic.vertex_count(), generic_face_mesh().vertex_count());
  const std::vector<Landmark> landmarks =
      read_landmarks_file(capture / files::kLandmarks, generic.vertex_count(), "generic");
  EXPECT_EQ(landmarks.size(), face_markers().size());
  const ImageFile photo = read_image(capture / files::photo("smile", "left"));
  EXPECT_EQ(photo.pixels.bounds(), Rect::from_size(64, 64));
  EXPECT_EQ(photo.header.colorspace, ColourConfig::current().working_space());
}

// The camera's noise on flat grey renders: its mean is the value, its variance the
// Poisson–Gaussian law's v·white/full_well + (read_noise·white/full_well)², the values are
// codes of the quantisation, clipped at white; each photo number has its own noise.
TEST(CameraNoise, FollowsThePoissonGaussianLawAndItsQuantisation) {
  const CameraNoise noise;  // 40000 e⁻ full well, 3 e⁻ read noise, white 1, 12 bits
  for (double v : {0.02, 0.3}) {
    const Image flat(Rect::from_size(256, 256), 3, float(v));
    const Image photo = photo_of(flat, 1, noise);
    double sum = 0, sum2 = 0;
    const double n = 256.0 * 256 * 3;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x)
        for (int c = 0; c < 3; ++c) {
          const double p = photo.at(x, y, c);
          sum += p;
          sum2 += p * p;
          const double code = p * 4095;
          EXPECT_NEAR(code, std::round(code), 1e-3) << x << "," << y;
        }
    const double mean = sum / n, variance = sum2 / n - mean * mean;
    const double expected = v / 40000 + std::pow(3.0 / 40000, 2) + 1.0 / (12 * 4095.0 * 4095.0);
    EXPECT_NEAR(mean, v, 4 * std::sqrt(expected / n));
    EXPECT_NEAR(variance / expected, 1.0, 0.02) << v;  // 196608 samples: ~0.3% sampling error
  }
  const Image bright(Rect::from_size(8, 8), 3, 2.0f);
  EXPECT_EQ(photo_of(bright, 1, noise).at(3, 3, 0), 1.0f);  // saturated at white
  const Image grey(Rect::from_size(8, 8), 3, 0.3f);
  EXPECT_NE(photo_of(grey, 1, noise).at(3, 3, 0), photo_of(grey, 2, noise).at(3, 3, 0));
  CameraNoise odd = noise;
  odd.bits = 10;
  EXPECT_THROW(photo_of(grey, 1, odd), Error);
}

}  // namespace
}  // namespace crease::sample
