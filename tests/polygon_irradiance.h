// SPDX-License-Identifier: Apache-2.0
#pragma once

// The analytic truth the rect light is tested against, shared by the light and integrator tests.

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "renderer/scene.h"

namespace crease::test {

/// Lambert's formula for the irradiance of a polygon of radiance L at p with normal +z:
/// E = L/2 · |Σ_k θ_k (a_k × a_k+1)/|a_k × a_k+1| · z|, θ_k the angle between the unit
/// directions a_k, a_k+1 toward consecutive corners.
inline double polygon_irradiance(const renderer::Light& rect, const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = rect.centre.cast<double>(), u = rect.edge_u.cast<double>(),
                        v = rect.edge_v.cast<double>();
  const Eigen::Vector3d corners[4] = {c - u / 2 - v / 2, c + u / 2 - v / 2, c + u / 2 + v / 2,
                                      c - u / 2 + v / 2};
  double sum = 0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d a = (corners[k] - p).normalized(),
                          b = (corners[(k + 1) % 4] - p).normalized();
    sum += std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * a.cross(b).normalized().z();
  }
  return rect.radiance[0] / 2.0 * std::abs(sum);
}

}  // namespace crease::test
