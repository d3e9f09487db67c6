// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string_view>

#include <Eigen/Core>

namespace crease {

/// `light` as a unit vector (camera space: x right, y up, z toward the camera; from the surface
/// toward the light). A non-unit vector is normalised, since only its direction means anything;
/// a zero, infinite or NaN one throws BadInput naming `what` (the option or file it came from).
Eigen::Vector3f unit_light(const Eigen::Vector3f& light, std::string_view what);

}  // namespace crease
