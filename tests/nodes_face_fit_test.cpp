// SPDX-License-Identifier: Apache-2.0
// The 3D thin-plate spline and the face fit. Truth: interpolation at the centres, exact
// reproduction of affine maps (an independent property of thin-plate splines with their affine
// part), normals recomputed here by cross products, and hand-made degenerate inputs.
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "nodes/error.h"
#include "nodes/mesh/face_fit.h"
#include "nodes/mesh/thin_plate_spline.h"
#include "tests/expect_error.h"
#include "tests/synthetic_meshes.h"

namespace crease {
namespace {

Eigen::MatrixXd random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd p(n, 3);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) p(i, d) = u(rng);
  return p;
}

TEST(ThinPlateSpline, InterpolatesAndReproducesAffineMaps) {
  const Eigen::MatrixXd c = random_points(30, 1) * 50 + Eigen::MatrixXd::Constant(30, 3, 200);
  const Eigen::MatrixXd values = random_points(30, 2);
  const ThinPlateSpline f(c, values, 0);
  for (int i = 0; i < 30; ++i)
    EXPECT_NEAR((f(c.row(i).transpose()) - values.row(i)).norm(), 0, 1e-10) << i;

  Eigen::Matrix3d A;
  A << 1.5, 0.2, -0.3, 0.1, 0.7, 0.4, -0.2, 0.3, 1.1;
  const Eigen::RowVector3d b(3, -4, 5);
  const Eigen::MatrixXd affine = (c * A.transpose()).rowwise() + b;
  const ThinPlateSpline g(c, affine, 0);
  const Eigen::MatrixXd elsewhere =
      random_points(50, 3) * 80 + Eigen::MatrixXd::Constant(50, 3, 190);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d x = elsewhere.row(i).transpose();
    const Eigen::RowVector3d truth = (A * x).transpose() + b;
    EXPECT_NEAR((g(x) - truth).norm(), 0, 1e-9 * truth.norm()) << i;
  }
}

TEST(ThinPlateSpline, RegularisationTradesTheValuesForSmoothness) {
  const Eigen::MatrixXd c = random_points(20, 4);
  const Eigen::MatrixXd values = random_points(20, 5).col(0);
  double previous = 0;
  for (double lambda : {1e-6, 1e-3, 1e-1, 10.0}) {
    const ThinPlateSpline f(c, values, lambda);
    double misfit = 0;
    for (int i = 0; i < 20; ++i) misfit += std::pow(f(c.row(i).transpose())(0) - values(i), 2);
    EXPECT_GT(misfit, previous) << lambda;
    previous = misfit;
  }
  EXPECT_LT(ThinPlateSpline(c, values, 1e-9)(c.row(0).transpose())(0) - values(0), 1e-6);
}

/// Landmark vertices spread over a UV sphere (away from the poles).
std::vector<int> sphere_landmarks(const Mesh& sphere) {
  std::vector<int> vertices;
  for (int v = 1; v < sphere.vertex_count() - 1; v += 37) vertices.push_back(v);
  return vertices;
}

/// Face normals of the fan triangles, recomputed from the positions.
std::vector<Eigen::Vector3d> fan_normals(const Mesh& m) {
  std::vector<Eigen::Vector3d> normals;
  int first = 0;
  for (int size : m.face_sizes) {
    auto p = [&](int k) {
      return m.positions[std::size_t(m.position_indices[std::size_t(first + k)])];
    };
    for (int k = 1; k + 1 < size; ++k) normals.push_back((p(k) - p(0)).cross(p(k + 1) - p(0)));
    first += size;
  }
  return normals;
}

int count_flips(const Mesh& before, const Mesh& after) {
  const std::vector<Eigen::Vector3d> a = fan_normals(before), b = fan_normals(after);
  int flips = 0;
  for (std::size_t i = 0; i < a.size(); ++i) flips += a[i].dot(b[i]) < 0;
  return flips;
}

/// The pre-aligned mesh, as the fit saw it: the generic moved by the fitted similarity.
Mesh prealigned(const Mesh& generic, const FaceFit& fit) {
  Mesh m = generic;
  for (Eigen::Vector3d& p : m.positions)
    p = fit.prealignment.scale * fit.prealignment.rotation * p + fit.prealignment.translation;
  return m;
}

/// The pose every test puts the markers in: a similarity (rotation, scale 1.7, shift).
Eigen::Vector3d pose(const Eigen::Vector3d& x) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return 1.7 * R * x + Eigen::Vector3d(10, -3, 2);
}

TEST(FaceFit, LandmarksLandOnSmoothlyDisplacedMarkersWithoutFlips) {
  const Mesh sphere = test::uv_sphere(1, 24, 48);
  std::vector<FitLandmark> landmarks;
  for (int v : sphere_landmarks(sphere)) {
    const Eigen::Vector3d& x = sphere.positions[std::size_t(v)];
    // A smooth bulge of up to 15% of the radius, then the pose.
    const Eigen::Vector3d bulged = x * (1 + 0.15 * x.z() * x.z() + 0.05 * x.x());
    landmarks.push_back({fmt::format("m{}", v), v, pose(bulged)});
  }
  ASSERT_GE(landmarks.size(), 20u);
  const FaceFit fit = fit_face(sphere, landmarks, {}, "sphere.obj");
  double worst = 0;
  for (const FitLandmark& l : landmarks)
    worst = std::max(worst, (fit.mesh.positions[std::size_t(l.vertex)] - l.target).norm());
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(fit.max_landmark_error, worst, 1e-15);
  EXPECT_EQ(fit.flipped_triangles, 0);
  EXPECT_EQ(fit.triangles, int(fan_normals(sphere).size()));
  // The pose is recovered (the bulge is nearly symmetric, so the scale a little larger).
  EXPECT_NEAR(fit.prealignment.scale, 1.7, 0.2);
  // UVs and topology unchanged; normals dropped.
  EXPECT_EQ(fit.mesh.uvs, sphere.uvs);
  EXPECT_EQ(fit.mesh.face_sizes, sphere.face_sizes);
  EXPECT_EQ(fit.mesh.position_indices, sphere.position_indices);
  EXPECT_EQ(fit.mesh.uv_indices, sphere.uv_indices);
  EXPECT_FALSE(fit.mesh.has_normals());
  // The rest bends smoothly: every vertex stays near the posed bulged sphere.
  double off = 0;
  for (std::size_t v = 0; v < sphere.positions.size(); ++v) {
    const Eigen::Vector3d& x = sphere.positions[v];
    const Eigen::Vector3d truth = pose(x * (1 + 0.15 * x.z() * x.z() + 0.05 * x.x()));
    off = std::max(off, (fit.mesh.positions[v] - truth).norm());
  }
  EXPECT_LT(off, 0.05 * 1.7);
  EXPECT_EQ(count_flips(prealigned(sphere, fit), fit.mesh), 0);
}

TEST(FaceFit, AffineMarkersMoveEveryVertexByThatMap) {
  const Mesh face = test::grid_mesh(test::face_point, 20);
  Eigen::Matrix3d A;
  A << 1.3, 0.4, 0.1, -0.2, 0.8, 0.3, 0.05, -0.1, 1.6;  // shear and unequal scales
  const Eigen::Vector3d b(0.5, 2, -1);
  std::vector<FitLandmark> landmarks;
  for (int v = 0; v < face.vertex_count(); v += 29)
    landmarks.push_back({fmt::format("m{}", v), v, A * face.positions[std::size_t(v)] + b});
  const FaceFit fit = fit_face(face, landmarks, {}, "face.obj");
  double worst = 0;
  for (std::size_t v = 0; v < face.positions.size(); ++v)
    worst = std::max(worst, (fit.mesh.positions[v] - (A * face.positions[v] + b)).norm());
  EXPECT_LT(worst, 1e-9);
  // det A > 0: an orientation-keeping map flips nothing.
  EXPECT_EQ(fit.flipped_triangles, 0);
}

TEST(FaceFit, CountsTheTrianglesAFoldFlips) {
  const Mesh face = test::grid_mesh(test::face_point, 16);
  std::vector<FitLandmark> landmarks;
  for (int v : {0, 16, 272, 288, 144, 76, 212}) {
    Eigen::Vector3d target = face.positions[std::size_t(v)];
    if (v == 144) target.x() += 0.6;  // drag the centre far past its neighbours: a fold
    landmarks.push_back({fmt::format("m{}", v), v, target});
  }
  const FaceFit fit = fit_face(face, landmarks, {}, "face.obj");
  const int flips = count_flips(prealigned(face, fit), fit.mesh);
  EXPECT_GT(flips, 0);
  EXPECT_EQ(fit.flipped_triangles, flips);
}

using test::error_kind_of;

TEST(FaceFit, RejectsLandmarksThatCannotFixAFit) {
  const Mesh face = test::grid_mesh(test::face_point, 8);
  auto at = [&](const std::string& name, int v) {
    return FitLandmark{name, v, face.positions[std::size_t(v)]};
  };
  std::string message;
  EXPECT_EQ(error_kind_of(
                [&] {
                  fit_face(face, {at("a", 0), at("b", 8), at("c", 80)}, {}, "f.obj");
                },
                &message),
            ErrorKind::BadInput);
  EXPECT_NE(message.find("f.obj: 3 landmarks matched; the fit needs at least 4"), std::string::npos)
      << message;
  // Landmarks of a flat grid lie on one plane.
  const Mesh flat = test::grid_mesh(
      [](const Eigen::Vector2d& uv) { return Eigen::Vector3d(uv.x(), uv.y(), 0); }, 8);
  std::vector<FitLandmark> planar;
  for (int v : {0, 8, 72, 80, 40})
    planar.push_back({fmt::format("p{}", v), v, flat.positions[std::size_t(v)]});
  EXPECT_EQ(error_kind_of([&] { fit_face(flat, planar, {}, "flat.obj"); }, &message),
            ErrorKind::BadInput);
  EXPECT_NE(message.find("lie on one plane"), std::string::npos) << message;
  EXPECT_EQ(error_kind_of(
                [&] {
                  fit_face(face, {at("a", 0), at("b", 8), at("c", 80), at("d", 40), at("e", 8)}, {},
                           "f.obj");
                },
                &message),
            ErrorKind::BadInput);
  EXPECT_NE(message.find("'b' and 'e' are at the same place"), std::string::npos) << message;
  EXPECT_EQ(error_kind_of(
                [&] {
                  fit_face(face,
                           {at("a", 0), at("b", 8), at("c", 80),
                            FitLandmark{"d", 999, Eigen::Vector3d::Zero()}},
                           {}, "f.obj");
                },
                &message),
            ErrorKind::BadInput);
  EXPECT_NE(message.find("'d' is vertex 999"), std::string::npos) << message;
  FaceFitOptions negative;
  negative.lambda = -1;
  EXPECT_EQ(error_kind_of([&] {
              fit_face(face, {at("a", 0), at("b", 8), at("c", 80), at("d", 40)}, negative, "f.obj");
            }),
            ErrorKind::BadInput);
}

}  // namespace
}  // namespace crease
