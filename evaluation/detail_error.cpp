// SPDX-License-Identifier: Apache-2.0
#include "evaluation/detail_error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "evaluation/angular_error.h"
#include "nodes/detail/apply_detail.h"

namespace crease {

Image detail_normals(const ConstImageView& detail) {
  Image normals(detail.bounds(), 4);
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  for (int y = detail.bounds().y0; y < detail.bounds().y1; ++y)
    for (int x = detail.bounds().x0; x < detail.bounds().x1; ++x) {
      const float* d = detail.pixel(x, y);
      if (!(d[3] > 0.5f)) continue;
      const Eigen::Vector3f n = detail_normal(up, up, {d[0], d[1], d[2]}, 1, DetailMode::Add);
      float* out = normals.pixel(x, y);
      for (int c = 0; c < 3; ++c) out[c] = n[c];
      out[3] = n.squaredNorm() > 0 ? 1.0f : 0.0f;
    }
  return normals;
}

DetailError detail_error(const ConstImageView& estimate_map, const ConstImageView& truth_map,
                         double wrinkle_deg) {
  constexpr double kDegrees = 180 / std::numbers::pi;
  const Image estimate = detail_normals(estimate_map);
  const Image truth = detail_normals(truth_map);
  Image flat(truth.bounds(), 4), wrinkled(truth.bounds(), 1);
  for (int y = truth.bounds().y0; y < truth.bounds().y1; ++y)
    for (int x = truth.bounds().x0; x < truth.bounds().x1; ++x) {
      flat.at(x, y, 2) = flat.at(x, y, 3) = 1;
      const double tilt = std::acos(std::clamp(double(truth.at(x, y, 2)), -1.0, 1.0)) * kDegrees;
      const bool seen = estimate.bounds().contains(x, y) && estimate.at(x, y, 3) > 0.5f;
      wrinkled.at(x, y, 0) = seen && tilt > wrinkle_deg ? 1.0f : 0.0f;
    }
  const AngularErrorStats error = angular_error(estimate, truth, truth.bounds(), wrinkled);
  const AngularErrorStats none = angular_error(flat, truth, truth.bounds(), wrinkled);
  return {error.mean_deg, none.mean_deg, error.pixels};
}

}  // namespace crease
