// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/tangent_frame.h"

#include <cmath>

namespace crease {

std::optional<UvDerivatives> triangle_uv_derivatives(const std::array<Eigen::Vector3d, 3>& p,
                                                     const std::array<Eigen::Vector2d, 3>& uv) {
  const Eigen::Vector2d d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
  const double det = d1.x() * d2.y() - d2.x() * d1.y();
  if (!(std::abs(det) > 1e-12 * d1.norm() * d2.norm())) return std::nullopt;
  const Eigen::Vector3d e1 = p[1] - p[0], e2 = p[2] - p[0];
  // [e1 e2] = [dP/du dP/dv] [d1 d2]: multiply by the 2×2 inverse.
  return UvDerivatives{(e1 * d2.y() - e2 * d1.y()) / det, (e2 * d1.x() - e1 * d2.x()) / det};
}

}  // namespace crease
