// SPDX-License-Identifier: Apache-2.0
// OpenSubdiv refinement (renderer/subdivision.h) against properties of the limit surface that
// follow from the schemes themselves, and the level chosen for a projected edge length.
#include <map>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "nodes/error.h"
#include "renderer/subdivision.h"
#include "renderer/subdivision_level.h"
#include "tests/synthetic_meshes.h"

namespace crease::renderer {
namespace {

Subdivision catmark(int level) {
  return {SubdivScheme::Catmark, level, {}};
}

/// The refined vertex nearest `p`.
int nearest(const Mesh& mesh, const Eigen::Vector3d& p) {
  int best = 0;
  for (int i = 1; i < mesh.vertex_count(); ++i)
    if ((mesh.positions[std::size_t(i)] - p).norm() <
        (mesh.positions[std::size_t(best)] - p).norm())
      best = i;
  return best;
}

TEST(Subdivision, CubeCornerReachesTheCatmullClarkLimitPoint) {
  // The limit of a vertex of valence n whose faces are quads is (n² v + 4 Σ e_j + Σ f_j) /
  // (n (n + 5)), e_j its edge neighbours and f_j the opposite corners of its faces (Halstead,
  // Kass & DeRose 1993). For the cube's corner (1, 1, 1): n = 3, Σ e = (1, 1, 1),
  // Σ f = (−1, −1, −1), so the limit is (9 + 4 − 1) / 24 (1, 1, 1) = (1/2, 1/2, 1/2).
  for (int level : {1, 3}) {
    const Mesh refined = subdivide(test::cube_mesh(1), catmark(level), "cube");
    const Eigen::Vector3d corner = refined.positions[std::size_t(nearest(refined, {1, 1, 1}))];
    EXPECT_NEAR((corner - Eigen::Vector3d(0.5, 0.5, 0.5)).norm(), 0, 1e-6) << "level " << level;
    // By the corner's threefold symmetry its limit normal is the diagonal, outward.
    const Eigen::Vector3d n = refined.normals[std::size_t(nearest(refined, {1, 1, 1}))];
    EXPECT_NEAR((n - Eigen::Vector3d::Ones().normalized()).norm(), 0, 1e-6);
  }
}

TEST(Subdivision, CubeLimitIsInsideTheHullAndKeepsItsSymmetry) {
  const Mesh refined = subdivide(test::cube_mesh(1), catmark(3), "cube");
  EXPECT_EQ(refined.face_count(), 6 * 64);
  double max_coordinate = 0;
  for (const Eigen::Vector3d& p : refined.positions) {
    EXPECT_LE(p.cwiseAbs().maxCoeff(), 1 + 1e-12);  // convex hull property
    max_coordinate = std::max(max_coordinate, p.cwiseAbs().maxCoeff());
    // The cube's mirror symmetries: every mirrored limit point is a limit point too.
    for (const Eigen::Vector3d& mirrored :
         {Eigen::Vector3d(-p.x(), p.y(), p.z()), Eigen::Vector3d(p.y(), p.x(), p.z())})
      EXPECT_NEAR((refined.positions[std::size_t(nearest(refined, mirrored))] - mirrored).norm(), 0,
                  1e-9);
  }
  // The face centres are on the limit surface's extreme points, strictly inside the hull.
  EXPECT_LT(max_coordinate, 1.0);
  EXPECT_GT(max_coordinate, 0.5);
  // Limit normals point out (away from the centre) everywhere on the closed convex limit.
  for (int i = 0; i < refined.vertex_count(); ++i)
    EXPECT_GT(refined.normals[std::size_t(i)].dot(refined.positions[std::size_t(i)]), 0);
}

TEST(Subdivision, SharpCreaseKeepsTheCubeEdge) {
  // With all 12 edges infinitely sharp every corner has three sharp edges, which makes it a
  // corner vertex of the crease rules (DeRose, Kass & Truong 1998): it stays where it is.
  Subdivision s = catmark(2);
  const Mesh cube = test::cube_mesh(1);
  for (int a = 0; a < 8; ++a)
    for (int bit : {1, 2, 4})
      if (!(a & bit)) s.creases.push_back({a, a | bit, 10});
  const Mesh refined = subdivide(cube, s, "cube");
  const Eigen::Vector3d corner = refined.positions[std::size_t(nearest(refined, {1, 1, 1}))];
  EXPECT_NEAR((corner - Eigen::Vector3d(1, 1, 1)).norm(), 0, 1e-6);
}

TEST(Subdivision, UvsAreContinuousAcrossSharedEdges) {
  // Two quads side by side sharing an edge and its UVs: after refinement every position on the
  // shared edge has one UV, whichever face's corner it is read from.
  const Mesh strip = test::grid_mesh(
      [](const Eigen::Vector2d& uv) {
        return Eigen::Vector3d(uv.x(), uv.y(), 0.2 * uv.x() * uv.x());
      },
      2);
  const Mesh refined = subdivide(strip, catmark(3), "strip");
  ASSERT_TRUE(refined.has_uvs());
  std::map<int, Eigen::Vector2d> uv_of_position;
  int shared = 0;
  for (int c = 0; c < refined.corner_count(); ++c) {
    const int p = refined.position_indices[std::size_t(c)];
    const Eigen::Vector2d uv = refined.uvs[std::size_t(refined.uv_indices[std::size_t(c)])];
    auto [it, inserted] = uv_of_position.emplace(p, uv);
    if (!inserted) {
      EXPECT_NEAR((it->second - uv).norm(), 0, 1e-12) << "position " << p;
      ++shared;
    }
  }
  EXPECT_GT(shared, 0);
  // The limit UVs stay in the layout and the layout's corners stay put (linear at corners);
  // OpenSubdiv's weights are floats, hence the tolerance.
  for (const Eigen::Vector2d& uv : refined.uvs) {
    EXPECT_GE(uv.minCoeff(), -1e-6);
    EXPECT_LE(uv.maxCoeff(), 1 + 1e-6);
  }
  bool corner_kept = false;
  for (const Eigen::Vector2d& uv : refined.uvs)
    corner_kept |= (uv - Eigen::Vector2d(1, 1)).norm() < 1e-9;
  EXPECT_TRUE(corner_kept);
}

TEST(Subdivision, UvSeamsStaySeams) {
  // The cube's faces each have their own UV square: positions on its edges have one UV per side.
  const Mesh refined = subdivide(test::cube_mesh(1), catmark(2), "cube");
  std::map<int, std::vector<Eigen::Vector2d>> uvs;
  for (int c = 0; c < refined.corner_count(); ++c)
    uvs[refined.position_indices[std::size_t(c)]].push_back(
        refined.uvs[std::size_t(refined.uv_indices[std::size_t(c)])]);
  const std::vector<Eigen::Vector2d>& corner = uvs[nearest(refined, {1, 1, 1})];
  ASSERT_EQ(corner.size(), 3u);
  for (const Eigen::Vector2d& uv : corner)  // each face's corner keeps its square's corner
    EXPECT_NEAR(std::min({uv.x(), 1 - uv.x()}) + std::min({uv.y(), 1 - uv.y()}), 0, 1e-9);
}

TEST(Subdivision, LoopRefinesTrianglesOnly) {
  Mesh tetra;
  tetra.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  tetra.face_sizes = {3, 3, 3, 3};
  tetra.position_indices = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
  const Mesh refined = subdivide(tetra, {SubdivScheme::Loop, 2, {}}, "tetra");
  EXPECT_EQ(refined.face_count(), 4 * 16);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < refined.vertex_count(); ++i) {
    sum += refined.positions[std::size_t(i)];
    EXPECT_GT(refined.normals[std::size_t(i)].dot(refined.positions[std::size_t(i)]), 0);
  }
  EXPECT_NEAR(sum.norm(), 0, 1e-9);  // the tetrahedron's symmetry group fixes only its centre
  EXPECT_NE(subdivision_problem(test::cube_mesh(1), {SubdivScheme::Loop, 1, {}}), "");
  EXPECT_THROW(subdivide(test::cube_mesh(1), {SubdivScheme::Loop, 1, {}}, "cube"), Error);
}

TEST(Subdivision, CreaseOffTheMeshIsBadInput) {
  Subdivision s = catmark(1);
  s.creases.push_back({0, 7, 2});  // the cube's body diagonal is no edge
  EXPECT_NE(subdivision_problem(test::cube_mesh(1), s).find("no edge"), std::string::npos);
}

TEST(Subdivision, ALevelBeyondTheTriangleBudgetIsBadInput) {
  // 64² quads: level L draws 2 × 4^L triangles a quad, 2^25 (the budget, exactly) at level 6.
  const Mesh grid = test::grid_mesh(
      [](const Eigen::Vector2d& uv) { return Eigen::Vector3d(uv.x(), uv.y(), 0); }, 64);
  EXPECT_EQ(subdivision_problem(grid, catmark(6)), "");
  const std::string problem = subdivision_problem(grid, catmark(7));
  EXPECT_NE(problem.find("level 7 would make 1.34e+08 triangles of the mesh's 4096 faces"),
            std::string::npos)
      << problem;
  EXPECT_NE(problem.find("lower the level"), std::string::npos) << problem;
  EXPECT_THROW(subdivide(grid, catmark(7), "grid"), Error);
}

/// The longest projected edge of `mesh` among edges with both ends in the plane z = 0 within
/// |x|, |y| ≤ 2 (the grid below, not the quads out of view).
double longest_grid_edge(const Mesh& mesh, const Camera& camera) {
  const auto on_grid = [](const Eigen::Vector3d& p) {
    return std::abs(p.z()) < 1e-9 && p.head<2>().cwiseAbs().maxCoeff() <= 2 + 1e-9;
  };
  double longest = 0;
  for (const auto& [i, j] : mesh_edges(mesh)) {
    const Eigen::Vector3d& p = mesh.positions[std::size_t(i)];
    const Eigen::Vector3d& q = mesh.positions[std::size_t(j)];
    if (on_grid(p) && on_grid(q))
      longest = std::max(longest, (camera.project(p) - camera.project(q)).norm());
  }
  return longest;
}

TEST(SubdivisionLevel, FewestLevelsForTheEdgeLengthInView) {
  // 4 × 4 quads of side 1 in z = 0, seen from z = 10 with a focal length of 100 px (200 px
  // wide, 90° across): the plane is parallel to the image, so every edge projects to 10 px.
  Mesh mesh = test::grid_mesh(
      [](const Eigen::Vector2d& uv) { return Eigen::Vector3d(4 * uv.x() - 2, 4 * uv.y() - 2, 0); },
      4);
  const Camera camera = look_at({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 90, 200, 200);
  const double edge = (camera.project({2, 0, 0}) - camera.project({1, 0, 0})).norm();
  ASSERT_NEAR(edge, 10, 1e-9);  // edges along x project to 10 px whatever their place
  // Quads the camera does not see: behind it, and beside it far outside the image. Each is
  // 100 units across, so counting either would ask for 3 to 7 more levels.
  for (const double z : {20.0, 0.0}) {
    const double x = z > 0 ? 0 : 1000;
    const int first = mesh.vertex_count();
    for (const auto& [dx, dy] : {std::pair{0, 0}, {100, 0}, {100, 100}, {0, 100}})
      mesh.positions.emplace_back(x + dx, dy, z);
    mesh.face_sizes.push_back(4);
    for (int k = 0; k < 4; ++k) mesh.position_indices.push_back(first + k);
  }
  mesh.uv_indices.clear();  // the added quads have none, and the level does not need them
  mesh.uvs.clear();
  ASSERT_EQ(mesh_problem(mesh), "");
  // ⌈log2(10 / e)⌉, within 1 to 8.
  EXPECT_EQ(level_for_edge_length(mesh, camera, 20), 1);
  EXPECT_EQ(level_for_edge_length(mesh, camera, 5), 1);
  EXPECT_EQ(level_for_edge_length(mesh, camera, 4.9), 2);
  EXPECT_EQ(level_for_edge_length(mesh, camera, 2.5), 2);
  EXPECT_EQ(level_for_edge_length(mesh, camera, 2), 3);
  EXPECT_EQ(level_for_edge_length(mesh, camera, 0.01), kMaxSubdivisionLevel);
  // The refined grid itself: at the chosen level its longest edge is within the length asked
  // for, and one level fewer it is not.
  for (const double e : {4.0, 2.0, 1.0}) {
    const int level = level_for_edge_length(mesh, camera, e);
    EXPECT_LE(longest_grid_edge(subdivide(mesh, catmark(level), "grid"), camera), e) << e;
    if (level > 1) {
      EXPECT_GT(longest_grid_edge(subdivide(mesh, catmark(level - 1), "grid"), camera), e) << e;
    }
  }
}

}  // namespace
}  // namespace crease::renderer
