// SPDX-License-Identifier: Apache-2.0
// Triangulation on a synthetic stereo face rig with known projections: exact recovery without
// noise, the error statistics first-order propagation predicts under pixel noise, refinement that
// never loses to the linear solution, and the markers left out (one view, behind a camera).
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "nodes/capture/triangulation.h"
#include "tests/expect_error.h"
#include "tests/synthetic_markers.h"

namespace crease {
namespace {
using test::expect_bad_input;

std::vector<PointView> views_of(const test::StereoRig& rig, const Eigen::Vector3d& X) {
  return {{&rig.left, rig.left.project(X)}, {&rig.right, rig.right.project(X)}};
}

TEST(Triangulation, JacobianMatchesCentralDifferences) {
  const test::StereoRig rig = test::stereo_rig();
  for (const Eigen::Vector3d& X : test::face_points(20, 4)) {
    const Eigen::Matrix<double, 2, 3> J = projection_jacobian(rig.right, X);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d h = 1e-4 * Eigen::Vector3d::Unit(k);
      const Eigen::Vector2d numeric = (rig.right.project(X + h) - rig.right.project(X - h)) / 2e-4;
      EXPECT_LT((J.col(k) - numeric).norm(), 1e-6 * numeric.norm() + 1e-9) << "column " << k;
    }
  }
}

TEST(Triangulation, NoiselessViewsGiveThePointBack) {
  const test::StereoRig rig = test::stereo_rig();
  for (const Eigen::Vector3d& X : test::face_points(200, 1)) {
    const std::vector<PointView> views = views_of(rig, X);
    const std::optional<Eigen::Vector3d> linear = triangulate_dlt(views);
    ASSERT_TRUE(linear);
    EXPECT_LT((*linear - X).norm(), 1e-9 * X.norm());
    const Eigen::Vector3d refined = refine_point(views, *linear);
    EXPECT_LT((refined - X).norm(), 1e-9 * X.norm());
  }
}

TEST(Triangulation, LinearSolutionDoesNotDependOnWorldUnits) {
  // The same rig in micrometres instead of millimetres: the conditioning makes the DLT's
  // algebraic problem the same, so the noisy solution scales with the world.
  const test::StereoRig mm = test::stereo_rig();
  test::StereoRig um = mm;
  um.left.t *= 1000;
  um.right.t *= 1000;
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const Eigen::Vector3d& X : test::face_points(20, 9)) {
    std::vector<PointView> a = views_of(mm, X);
    for (PointView& v : a) v.pixel += Eigen::Vector2d(noise(rng), noise(rng));
    std::vector<PointView> b = a;
    b[0].camera = &um.left;
    b[1].camera = &um.right;
    const Eigen::Vector3d in_mm = *triangulate_dlt(a), in_um = *triangulate_dlt(b);
    EXPECT_LT((in_um / 1000 - in_mm).norm(), 1e-9 * in_mm.norm());
  }
}

TEST(Triangulation, NoisyErrorsFollowTheFirstOrderCovariance) {
  // With pixel noise N(0, σ²) on both coordinates of both views, the 3D error of the geometric
  // least-squares point is to first order N(0, Σ), Σ = σ² (JᵀJ)⁻¹ with J the two views'
  // stacked projection Jacobians at the true point (propagation of covariance, H&Z §5.2.3).
  // So d² = eᵀΣ⁻¹e is χ² with 3 degrees of freedom: mean 3, variance 6.
  const test::StereoRig rig = test::stereo_rig();
  constexpr double kSigma = 0.5;
  constexpr int kPoints = 4000;
  std::mt19937 rng(12);
  std::normal_distribution<double> noise(0.0, kSigma);
  double sum_d2 = 0;
  int outside_95 = 0;
  for (const Eigen::Vector3d& X : test::face_points(kPoints, 3)) {
    std::vector<PointView> views = views_of(rig, X);
    for (PointView& v : views) v.pixel += Eigen::Vector2d(noise(rng), noise(rng));
    const Eigen::Vector3d linear = *triangulate_dlt(views);
    const Eigen::Vector3d refined = refine_point(views, linear);

    // Refinement never loses to the linear point, and ends where the gradient vanishes.
    double before = 0, after = 0;
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    for (const PointView& v : views) {
      before += std::pow(reprojection_error(v, linear), 2);
      after += std::pow(reprojection_error(v, refined), 2);
      gradient += projection_jacobian(*v.camera, refined).transpose() *
                  (v.camera->project(refined) - v.pixel);
    }
    ASSERT_LE(after, before * (1 + 1e-12));
    EXPECT_LT(gradient.norm(), 1e-6) << "not a minimum";

    Eigen::Matrix<double, 4, 3> J;
    J << projection_jacobian(rig.left, X), projection_jacobian(rig.right, X);
    const Eigen::Vector3d e = refined - X;
    const double d2 = e.dot(J.transpose() * J * e) / (kSigma * kSigma);
    sum_d2 += d2;
    outside_95 += d2 > 7.814728;  // χ²₃ 95% quantile
  }
  const double mean_d2 = sum_d2 / kPoints;
  // Five standard errors: √(6/N) for the mean, √(0.05·0.95/N) for the tail fraction.
  EXPECT_NEAR(mean_d2, 3.0, 5 * std::sqrt(6.0 / kPoints));
  EXPECT_NEAR(double(outside_95) / kPoints, 0.05, 5 * std::sqrt(0.05 * 0.95 / kPoints));
}

Markers markers_2d(const std::vector<std::string>& names, const std::vector<Eigen::Vector2d>& at) {
  Markers m;
  m.names = names;
  m.positions.resize(Eigen::Index(at.size()), 2);
  for (std::size_t i = 0; i < at.size(); ++i) m.positions.row(Eigen::Index(i)) = at[i].transpose();
  return m;
}

TEST(Triangulation, MarkersInOneViewOrBehindACameraAreLeftOutAndReported) {
  const test::StereoRig rig = test::stereo_rig();
  const std::vector<Eigen::Vector3d> X = test::face_points(3, 5);
  // Behind the right camera, in front of the left; and behind both.
  const Eigen::Vector3d f_right = rig.right.R.row(2).transpose();
  const Eigen::Vector3d behind_right = rig.right.centre() - 50 * f_right;
  ASSERT_GT(rig.left.to_camera(behind_right).z(), 0);
  const Eigen::Vector3d behind_both(0, 0, 1200);
  auto l = [&](const Eigen::Vector3d& p) { return rig.left.project(p); };
  auto r = [&](const Eigen::Vector3d& p) { return rig.right.project(p); };
  const Markers left =
      markers_2d({"only_left", "a", "b", "back_r", "back_both", "c"},
                 {l(X[0]), l(X[0]), l(X[1]), l(behind_right), l(behind_both), l(X[2])});
  const Markers right =
      markers_2d({"c", "back_both", "only_right", "back_r", "a", "b"},
                 {r(X[2]), r(behind_both), r(X[1]), r(behind_right), r(X[0]), r(X[1])});
  const StereoTriangulation t = triangulate_markers(left, right, rig.left, rig.right, "cams");
  EXPECT_EQ(t.points.names, (std::vector<std::string>{"a", "b", "c"}));
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT((t.points.positions.row(i).transpose() - X[std::size_t(i)]).norm(), 1e-9 * 80);
    EXPECT_LT(t.markers[std::size_t(i)].rms(), 1e-6);
  }
  EXPECT_EQ(t.left_only, std::vector<std::string>{"only_left"});
  EXPECT_EQ(t.right_only, std::vector<std::string>{"only_right"});
  ASSERT_EQ(t.rejected.size(), 2u);
  EXPECT_EQ(t.rejected[0].name, "back_r");
  EXPECT_NE(t.rejected[0].reason.find("behind the right camera"), std::string::npos)
      << t.rejected[0].reason;
  EXPECT_EQ(t.rejected[1].name, "back_both");
  EXPECT_NE(t.rejected[1].reason.find("behind both cameras"), std::string::npos)
      << t.rejected[1].reason;

  test::StereoRig same = rig;
  same.right.t = same.right.R * -same.left.centre();
  expect_bad_input([&] { triangulate_markers(left, right, same.left, same.right, "cams.json"); },
                   {"cams.json", "same centre"});
}

}  // namespace
}  // namespace crease
