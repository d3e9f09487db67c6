// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/light_direction.h"

#include <cmath>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {

Eigen::Vector3f unit_light(const Eigen::Vector3f& light, std::string_view what) {
  if (!light.allFinite())
    throw_bad_input(fmt::format("{}: the light ({}, {}, {}) is not a finite vector", what,
                                light.x(), light.y(), light.z()));
  // Normalised in double: a tiny but non-zero float vector would underflow in its squared norm.
  const Eigen::Vector3d d = light.cast<double>();
  const double length = d.norm();
  if (!(length > 0)) throw_bad_input(fmt::format("{}: the light (0, 0, 0) has no direction", what));
  return (d / length).cast<float>();
}

}  // namespace crease
