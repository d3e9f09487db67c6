// SPDX-License-Identifier: Apache-2.0
#include "nodes/tangent_frame.h"

#include <cmath>

#include <Eigen/Geometry>

namespace crease {
namespace {

/// `v` without its component along the unit `n`, normalised; empty when nothing is left of it.
std::optional<Eigen::Vector3d> perpendicular_unit(const Eigen::Vector3d& v,
                                                  const Eigen::Vector3d& n) {
  const Eigen::Vector3d p = v - n * n.dot(v);
  const double length_squared = p.squaredNorm();
  // Relative test: dP/du at 1e-12 of its length off the normal has lost every meaningful digit.
  // (Squared, which spares a square root on every shading point.)
  if (!(length_squared > 1e-24 * v.squaredNorm())) return std::nullopt;
  return p / std::sqrt(length_squared);
}

}  // namespace

TangentFrame tangent_frame(const Eigen::Vector3d& normal, const Eigen::Vector3d& dp_du,
                           const Eigen::Vector3d& dp_dv) {
  TangentFrame frame;
  frame.normal = normal.normalized();
  const Eigen::Vector3d& n = frame.normal;
  if (std::optional<Eigen::Vector3d> t = perpendicular_unit(dp_du, n)) {
    frame.tangent = *t;
    const Eigen::Vector3d nt = n.cross(frame.tangent);
    frame.sign = nt.dot(dp_dv) < 0 ? -1.0 : 1.0;
    frame.bitangent = frame.sign * nt;
  } else if (std::optional<Eigen::Vector3d> b = perpendicular_unit(dp_dv, n)) {
    frame.bitangent = *b;
    frame.tangent = b->cross(n);
  } else {
    // Any perpendicular: start from the axis least aligned with n, so the cross is well scaled.
    Eigen::Index axis = 0;
    n.cwiseAbs().minCoeff(&axis);
    frame.tangent = n.cross(Eigen::Vector3d::Unit(axis)).normalized();
    frame.bitangent = n.cross(frame.tangent);
  }
  return frame;
}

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
