// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/bilinear_sample.h"

#include <algorithm>
#include <cmath>

namespace crease {

BilinearSample sample_bilinear(const ConstImageView& map, const Eigen::Vector2d& position) {
  BilinearSample sample;
  if (!position.allFinite()) return sample;
  const double fx = position.x() - 0.5, fy = position.y() - 0.5;
  const double x0 = std::floor(fx), y0 = std::floor(fy);
  const double tx = fx - x0, ty = fy - y0;
  const Rect& bounds = map.bounds();
  // Far outside the bounds (including values an int cannot hold) nothing is read.
  if (x0 < bounds.x0 - 1 || x0 >= bounds.x1 || y0 < bounds.y0 - 1 || y0 >= bounds.y1) return sample;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      const int x = int(x0) + dx, y = int(y0) + dy;
      if (!bounds.contains(x, y)) continue;
      const float* p = map.pixel(x, y);
      const Eigen::Vector3d rgb(p[0], p[1], p[2]);
      const double a = std::clamp(double(p[3]), 0.0, 1.0);
      const double w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * a;
      if (!(w > 0) || !rgb.allFinite()) continue;
      sum += w * rgb;
      sample.weight += w;
    }
  if (sample.weight > 0) sample.rgb = sum / sample.weight;
  return sample;
}

}  // namespace crease
