// SPDX-License-Identifier: Apache-2.0
#include "method/light_choice.h"

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/normals/light_direction.h"
#include "nodes/normals/light_estimation.h"

namespace crease {

Eigen::Vector3f given_light(const Eigen::Vector3f& light, const std::string& what) {
  const Eigen::Vector3f s = unit_light(light, what);
  if (!(s.z() > 0))
    throw_bad_input(fmt::format(
        "{}: the light is behind the subject (z ≤ 0 in camera space: x right, y up, z toward "
        "the camera)",
        what));
  return s;
}

Eigen::Vector3f estimated_light(const ConstImageView& luminance, const ConstImageView& mask,
                                const ConstImageView& albedo, const std::string& what) {
  LightEstimationOptions options;
  options.albedo = albedo;
  try {
    return estimate_light(luminance, mask, luminance.bounds(), options).light;
  } catch (const Error& e) {
    throw_bad_input(fmt::format("{}: {}", what, e.what()));
  }
}

}  // namespace crease
