// SPDX-License-Identifier: Apache-2.0
// The mesh type, its fan triangulation, shading normals and tangent frames. Truth: hand-built
// polygons, affine maps whose derivatives are known, and finite differences of the analytic
// parametrisations the generated meshes sample.
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "nodes/error.h"
#include "nodes/mesh/fan_triangles.h"
#include "nodes/mesh/mesh.h"
#include "nodes/mesh/mesh_shading.h"
#include "nodes/mesh/tangent_frame.h"
#include "tests/synthetic_meshes.h"

namespace crease {
namespace {

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / std::numbers::pi;
}

/// A triangle, a quad and a pentagon in the z = 0 plane, counter-clockwise seen from +z.
Mesh polygons() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0},   {1, 1, 0},   {0, 1, 0},  {2, 0, 0},
                 {3, 0, 0}, {3.5, 1, 0}, {2.5, 2, 0}, {1.5, 1, 0}};
  m.face_sizes = {3, 4, 5};
  m.position_indices = {0, 1, 2, 0, 1, 2, 3, 4, 5, 6, 7, 8};
  return m;
}

void expect_orthonormal(const TangentFrame& f, double tolerance = 1e-12) {
  EXPECT_NEAR(f.tangent.norm(), 1, tolerance);
  EXPECT_NEAR(f.bitangent.norm(), 1, tolerance);
  EXPECT_NEAR(f.normal.norm(), 1, tolerance);
  EXPECT_NEAR(f.tangent.dot(f.bitangent), 0, tolerance);
  EXPECT_NEAR(f.tangent.dot(f.normal), 0, tolerance);
  EXPECT_NEAR(f.bitangent.dot(f.normal), 0, tolerance);
}

TEST(FanTriangles, EachFaceBecomesAFanFromItsFirstCorner) {
  const Mesh m = polygons();
  ASSERT_EQ(mesh_problem(m), "");
  const std::vector<MeshTriangle> t = fan_triangles(m);
  ASSERT_EQ(t.size(), 1u + 2u + 3u);
  const std::vector<std::array<int, 3>> corners{{0, 1, 2}, {3, 4, 5},  {3, 5, 6},
                                                {7, 8, 9}, {7, 9, 10}, {7, 10, 11}};
  const std::vector<int> faces{0, 1, 1, 2, 2, 2};
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].corners, corners[i]) << i;
    EXPECT_EQ(t[i].face, faces[i]) << i;
  }
  EXPECT_EQ(face_offsets(m), (std::vector<int>{0, 3, 7, 12}));
  // The pentagon's fan covers its area (shoelace: 2.5) with normals along +z.
  double area = 0;
  for (std::size_t i = 3; i < 6; ++i) {
    const Eigen::Vector3d n = area_normal(m, t[i]);
    EXPECT_GT(n.z(), 0);
    area += n.norm() / 2;
  }
  EXPECT_NEAR(area, 2.5, 1e-12);
  EXPECT_EQ(area_normal(m, t[0]), Eigen::Vector3d(0, 0, 1));
}

TEST(MeshProblem, NamesEachInconsistency) {
  Mesh m = polygons();
  m.face_sizes[0] = 2;
  EXPECT_NE(mesh_problem(m).find("at least 3"), std::string::npos) << mesh_problem(m);
  m = polygons();
  m.position_indices[4] = 9;
  EXPECT_NE(mesh_problem(m).find("position index 9"), std::string::npos) << mesh_problem(m);
  m = polygons();
  m.uvs = {{0, 0}};
  m.uv_indices = {0, 0};
  EXPECT_NE(mesh_problem(m).find("2 UV indices for 12 corners"), std::string::npos)
      << mesh_problem(m);
  m = polygons();
  m.positions[3].y() = std::nan("");
  EXPECT_NE(mesh_problem(m).find("position 3 is not finite"), std::string::npos);
  m = polygons();
  m.face_sizes.push_back(3);
  EXPECT_NE(mesh_problem(m).find("15 corners but 12"), std::string::npos) << mesh_problem(m);
}

TEST(TangentFrame, OrthonormalAlongUTowardVForAnyInput) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  auto random = [&] { return Eigen::Vector3d(g(rng), g(rng), g(rng)); };
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d n = random(), du = random(), dv = random();
    const TangentFrame f = tangent_frame(n, du, dv);
    expect_orthonormal(f);
    EXPECT_NEAR((f.normal - n.normalized()).norm(), 0, 1e-12);
    // T is dP/du's part in the tangent plane, so it makes the smallest angle with dP/du.
    const Eigen::Vector3d projected = du - n.normalized() * n.normalized().dot(du);
    EXPECT_NEAR(angle_deg(f.tangent, projected), 0, 1e-9);
    EXPECT_GE(f.bitangent.dot(dv), 0) << "B points toward +v";
    // The sign is the handedness of (dP/du, dP/dv, n) and of the frame itself.
    const double handedness = du.cross(dv).dot(n) > 0 ? 1 : -1;
    EXPECT_EQ(f.sign, handedness);
    EXPECT_NEAR(f.tangent.cross(f.bitangent).dot(f.normal), f.sign, 1e-12);
    // to_world inverts to_tangent, keeping length.
    const Eigen::Vector3d v = random();
    EXPECT_NEAR((f.to_world(f.to_tangent(v)) - v).norm(), 0, 1e-12);
    EXPECT_NEAR(f.to_tangent(v).norm(), v.norm(), 1e-12);
  }
}

TEST(TangentFrame, DegenerateDerivativesStillGiveAFrame) {
  const Eigen::Vector3d n(0, 0, 2);
  // dP/du along the normal: T comes from dP/dv, B along dP/dv's tangent part.
  TangentFrame f = tangent_frame(n, {0, 0, 1}, {0.3, 1, 0.5});
  expect_orthonormal(f);
  EXPECT_NEAR(angle_deg(f.bitangent, {0.3, 1, 0}), 0, 1e-9);
  EXPECT_EQ(f.sign, 1);
  EXPECT_NEAR(f.tangent.cross(f.bitangent).dot(f.normal), 1, 1e-12);
  // Both zero: any orthonormal frame around the normal.
  f = tangent_frame(n, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  expect_orthonormal(f);
  EXPECT_NEAR((f.normal - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-15);
}

TEST(TriangleUvDerivatives, RecoverTheColumnsOfAnAffineMap) {
  Eigen::Matrix<double, 3, 2> A;
  A << 2, -1, 0.5, 3, 1, 0.25;
  const Eigen::Vector3d c(4, 5, 6);
  const std::array<Eigen::Vector2d, 3> uv{Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(0.7, 0.3),
                                          Eigen::Vector2d(0.2, 0.9)};
  std::array<Eigen::Vector3d, 3> p;
  for (int k = 0; k < 3; ++k) p[std::size_t(k)] = A * uv[std::size_t(k)] + c;
  const std::optional<UvDerivatives> d = triangle_uv_derivatives(p, uv);
  ASSERT_TRUE(d);
  EXPECT_NEAR((d->dp_du - A.col(0)).norm(), 0, 1e-12);
  EXPECT_NEAR((d->dp_dv - A.col(1)).norm(), 0, 1e-12);
  // Collinear UVs have no derivatives.
  EXPECT_FALSE(triangle_uv_derivatives(p, {uv[0], uv[1], uv[0] + 2 * (uv[1] - uv[0])}));
}

TEST(CornerNormals, SphereNormalsAreRadialAndGivenNormalsWin) {
  const Mesh sphere = test::uv_sphere(2.0, 24, 48);
  ASSERT_EQ(mesh_problem(sphere), "");
  const std::vector<MeshTriangle> t = fan_triangles(sphere);
  const std::vector<Eigen::Vector3d> n = corner_normals(sphere, t);
  double worst = 0;
  for (int c = 0; c < sphere.corner_count(); ++c) {
    const Eigen::Vector3d& p =
        sphere.positions[std::size_t(sphere.position_indices[std::size_t(c)])];
    EXPECT_NEAR(n[std::size_t(c)].norm(), 1, 1e-12);
    worst = std::max(worst, angle_deg(n[std::size_t(c)], p));
  }
  // A symmetric vertex neighbourhood averages to the radial direction exactly; the sphere's
  // rings are symmetric about every vertex's meridian but not its parallel: a small bias.
  EXPECT_LT(worst, 0.5);

  Mesh given = polygons();
  given.normals = {{0, 0, 3}, {0, 1, 1}};
  given.normal_indices.assign(std::size_t(given.corner_count()), 0);
  given.normal_indices[5] = 1;
  const std::vector<Eigen::Vector3d> g = corner_normals(given, fan_triangles(given));
  EXPECT_EQ(g[0], Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR((g[5] - Eigen::Vector3d(0, 1, 1).normalized()).norm(), 0, 1e-15);
}

/// Finite-difference dP/du and dP/dv of `surface` at `uv`.
std::pair<Eigen::Vector3d, Eigen::Vector3d> derivatives(const test::Surface& surface,
                                                        const Eigen::Vector2d& uv) {
  const double h = 1e-6;
  return {(surface(uv + Eigen::Vector2d(h, 0)) - surface(uv - Eigen::Vector2d(h, 0))) / (2 * h),
          (surface(uv + Eigen::Vector2d(0, h)) - surface(uv - Eigen::Vector2d(0, h))) / (2 * h)};
}

/// The largest angle between the mesh's frame and the analytic one, over interior sample points.
struct FrameError {
  double tangent = 0, bitangent = 0, normal = 0;
};

FrameError frame_error(const Mesh& mesh, const test::Surface& surface, double margin) {
  const MeshShading shading(mesh, "test mesh");
  FrameError worst;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  for (std::size_t t = 0; t < shading.triangles().size(); ++t) {
    Eigen::Vector3d b(unit(rng), unit(rng), unit(rng));
    b /= b.sum();
    const MeshShading::Point p = shading.evaluate(int(t), b);
    if (p.uv.minCoeff() < margin || p.uv.maxCoeff() > 1 - margin) continue;
    expect_orthonormal(p.frame);
    auto [du, dv] = derivatives(surface, p.uv);
    const Eigen::Vector3d n = du.cross(dv).normalized();
    worst.normal = std::max(worst.normal, angle_deg(p.frame.normal, n));
    worst.tangent = std::max(worst.tangent, angle_deg(p.frame.tangent, du - n * n.dot(du)));
    worst.bitangent = std::max(worst.bitangent, angle_deg(p.frame.bitangent, n.cross(du)));
    EXPECT_EQ(p.frame.sign, 1);
  }
  return worst;
}

TEST(MeshShading, FramesFollowTheAnalyticParametrisation) {
  // The face-like patch: the frame's error shrinks with the grid, faster than the spacing (on a
  // regular grid the vertex normals' first-order errors cancel; here 8° at 24 quads a side and
  // under 1° at 96).
  const test::Surface face = test::face_point;
  const FrameError coarse = frame_error(test::grid_mesh(face, 24), face, 0.02);
  const FrameError fine = frame_error(test::grid_mesh(face, 96), face, 0.02);
  EXPECT_LT(fine.tangent, 1.0);
  EXPECT_LT(fine.bitangent, 1.0);
  EXPECT_LT(fine.normal, 1.0);
  EXPECT_LT(fine.tangent, coarse.tangent / 4);
  EXPECT_LT(fine.normal, coarse.normal / 4);
  // The sphere away from its poles.
  const test::Surface sphere = [](const Eigen::Vector2d& uv) { return test::sphere_point(uv, 1); };
  const FrameError s = frame_error(test::uv_sphere(1, 32, 64), sphere, 0.1);
  EXPECT_LT(s.tangent, 1.0);
  EXPECT_LT(s.normal, 1.0);
}

TEST(MeshShading, MirroredUvsFlipTheSignAndKeepTowardPlusU) {
  // u runs toward −x: T must follow +u, so point −x, and B (+v = +y) = sign · N × T needs −1.
  Mesh m = test::grid_mesh(
      [](const Eigen::Vector2d& uv) { return Eigen::Vector3d(-uv.x(), uv.y(), 0); }, 4);
  // Reverse the corners so the normal still points +z.
  for (std::size_t f = 0; f < m.position_indices.size(); f += 4) {
    std::swap(m.position_indices[f + 1], m.position_indices[f + 3]);
    std::swap(m.uv_indices[f + 1], m.uv_indices[f + 3]);
  }
  const MeshShading shading(m, "mirrored");
  for (std::size_t t = 0; t < shading.triangles().size(); ++t) {
    const MeshShading::Point p = shading.evaluate(int(t), Eigen::Vector3d::Constant(1.0 / 3));
    EXPECT_NEAR((p.frame.normal - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
    EXPECT_NEAR((p.frame.tangent + Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
    EXPECT_NEAR((p.frame.bitangent - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
    EXPECT_EQ(p.frame.sign, -1);
  }
}

TEST(MeshShading, NeedsUvsAndAConsistentMesh) {
  Mesh m = polygons();
  try {
    MeshShading shading(m, "plain.obj");
    ADD_FAILURE() << "a mesh without UVs was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("plain.obj: the mesh has no texture coordinates"),
              std::string::npos)
        << e.what();
  }
  m.uvs = {{0, 0}};
  m.uv_indices.assign(std::size_t(m.corner_count()), 1);
  EXPECT_THROW(MeshShading(m, "bad.obj"), Error);
}

}  // namespace
}  // namespace crease
