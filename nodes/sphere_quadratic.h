// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace crease {

/// The unit vector n minimising nᵀMn − 2cᵀn for a symmetric 3×3 M: the global minimum of a
/// quadratic on the sphere (the trust-region subproblem on its boundary; Moré & Sorensen,
/// "Computing a trust region step", SISSC 1983). Used for per-pixel normal updates, where a
/// pixel's brightness, integrability and smoothness terms are all quadratic in its unit normal.
Eigen::Vector3d minimise_quadratic_on_sphere(const Eigen::Matrix3d& m, const Eigen::Vector3d& c);

}  // namespace crease
