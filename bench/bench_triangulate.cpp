// SPDX-License-Identifier: Apache-2.0
// Accuracy of markers to 3D on synthetic data with known truth, as a table:
// - triangulation on a stereo face rig (tests/synthetic_markers.h: 1600×1200 px, f = 2000 px,
//   600 mm away, ±15°) against pixel noise: mean and RMS 3D error (mm), the RMS the first-order
//   covariance σ²(JᵀJ)⁻¹ predicts, mean Mahalanobis d² (3 when the prediction holds), and the
//   reprojection RMS of the DLT point and after refinement;
// - marker detection on rendered anti-aliased dots (radius 4 to 7 px) on textured skin against
//   sensor noise: mean and max centre error (px), dots found.
// A plain program that prints two tables; runs in about a second.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "nodes/capture/blob_detection.h"
#include "nodes/capture/marker_score.h"
#include "nodes/capture/triangulation.h"
#include "tests/synthetic_markers.h"

using namespace crease;

namespace {

void triangulation_table() {
  constexpr int kPoints = 5000;
  const test::StereoRig rig = test::stereo_rig();
  const std::vector<Eigen::Vector3d> points = test::face_points(kPoints, 77);
  fmt::print("Triangulation, {} points on a face-sized cap, stereo rig 600 mm away at ±15°\n",
             kPoints);
  fmt::print("{:>8} {:>12} {:>12} {:>14} {:>8} {:>12} {:>12}\n", "sigma px", "mean 3D mm",
             "RMS 3D mm", "predicted mm", "mean d2", "DLT RMS px", "LM RMS px");
  for (double sigma : {0.0, 0.1, 0.25, 0.5, 1.0, 2.0}) {
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 1.0);
    double sum_error = 0, sum_sq_error = 0, sum_trace = 0, sum_d2 = 0, dlt_sq = 0, lm_sq = 0;
    for (const Eigen::Vector3d& X : points) {
      std::vector<PointView> views = {{&rig.left, rig.left.project(X)},
                                      {&rig.right, rig.right.project(X)}};
      for (PointView& v : views) v.pixel += sigma * Eigen::Vector2d(noise(rng), noise(rng));
      const Eigen::Vector3d linear = *triangulate_dlt(views);
      const Eigen::Vector3d refined = refine_point(views, linear);
      Eigen::Matrix<double, 4, 3> J;
      J << projection_jacobian(rig.left, X), projection_jacobian(rig.right, X);
      const Eigen::Matrix3d information = J.transpose() * J;
      const Eigen::Vector3d e = refined - X;
      sum_error += e.norm();
      sum_sq_error += e.squaredNorm();
      sum_trace += sigma * sigma * information.inverse().trace();
      if (sigma > 0) sum_d2 += e.dot(information * e) / (sigma * sigma);
      for (const PointView& v : views) {
        dlt_sq += std::pow(reprojection_error(v, linear), 2);
        lm_sq += std::pow(reprojection_error(v, refined), 2);
      }
    }
    const double n = kPoints;
    fmt::print("{:>8.2f} {:>12.4g} {:>12.4g} {:>14.4g} {:>8.3f} {:>12.4g} {:>12.4g}\n", sigma,
               sum_error / n, std::sqrt(sum_sq_error / n), std::sqrt(sum_trace / n),
               sigma > 0 ? sum_d2 / n : 0.0, std::sqrt(dlt_sq / (2 * n)),
               std::sqrt(lm_sq / (2 * n)));
  }
}

void detection_table() {
  constexpr int kImages = 4;
  fmt::print(
      "\nMarker detection, {} images of 24 dots (radius 4 to 7 px) on textured skin "
      "(4% pore texture), default options\n",
      kImages);
  fmt::print("{:>10} {:>8} {:>12} {:>12}\n", "noise", "found", "mean px", "max px");
  for (double noise : {0.0, 0.0025, 0.005, 0.01, 0.02}) {
    double sum = 0, worst = 0;
    int found = 0, total = 0;
    for (int image = 0; image < kImages; ++image) {
      test::DotImageOptions options;
      options.noise = noise;
      options.seed = std::uint32_t(100 + image);
      const Markers layout =
          test::dot_layout(options.bounds.padded(-15), 24, 24, std::uint32_t(image + 1));
      std::vector<test::Dot> dots;
      for (int i = 0; i < layout.size(); ++i)
        dots.push_back({layout.positions.row(i).transpose(), 4.0 + 0.125 * i});
      const Image photo = test::render_dots(dots, options);
      Image score(photo.bounds(), 1);
      marker_score(score, photo, photo.bounds(), {options.dot_colour});
      const BlobDetection blobs = detect_blobs(score, photo.bounds(), {});
      for (const test::Dot& dot : dots) {
        ++total;
        double nearest = INFINITY;
        for (const Blob& b : blobs.blobs)
          nearest = std::min(nearest, (b.centre - dot.centre).norm());
        if (nearest > 1.0) continue;
        ++found;
        sum += nearest;
        worst = std::max(worst, nearest);
      }
    }
    fmt::print("{:>10.4f} {:>4}/{:<3} {:>12.4f} {:>12.4f}\n", noise, found, total,
               found ? sum / found : 0.0, worst);
  }
  fmt::print("(noise: standard deviation per channel, linear; the skin is 0.17 to 0.46)\n");
}

}  // namespace

int main() {
  triangulation_table();
  detection_table();
  return 0;
}
