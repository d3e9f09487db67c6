// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace crease::renderer {

/// A colour triple: radiance (W·sr⁻¹·m⁻² up to the scene's own scale), irradiance or reflectance,
/// always in the working space, scene-linear ACEScg (AP1 primaries, D60 white). Textures and
/// environment maps are converted into it when read; nothing in the renderer converts colour.
using Rgb = Eigen::Array3f;

/// The luminance of an ACEScg triple (the Y row of AP1 to XYZ): light and lobe choices weigh by it.
inline float luminance(const Rgb& c) {
  return 0.2722287f * c[0] + 0.6740818f * c[1] + 0.0536895f * c[2];
}

}  // namespace crease::renderer
