// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace crease {

/// The unit vector n minimising nᵀMn − 2cᵀn for a symmetric 3×3 M: the global minimum of a
/// quadratic on the sphere (the trust-region subproblem on its boundary; Moré & Sorensen,
/// "Computing a trust region step", SISSC 1983). Used for per-pixel normal updates, where a
/// pixel's brightness, integrability and smoothness terms are all quadratic in its unit normal.
/// `guess` (optional, unit) only sets where the search for the Lagrange multiplier starts: the
/// minimum does not depend on it beyond rounding, and a guess near the minimum (the normal the
/// pixel had before its update) saves most of the search's steps.
Eigen::Vector3d minimise_quadratic_on_sphere(const Eigen::Matrix3d& m, const Eigen::Vector3d& c,
                                             const Eigen::Vector3d* guess = nullptr);

}  // namespace crease
