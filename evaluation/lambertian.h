// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

struct LambertianOptions {
  Eigen::Vector3f light{0, 0, 1};  ///< toward the light, camera space (x right, y up, z to camera)
  float albedo = 1.0f;             ///< the brightness of a surface facing the light
  float ambient = 0.0f;            ///< added everywhere: the image's black level
};

/// The image a Lambertian surface with these normals gives under a directional light:
/// I = ambient + albedo · max(0, N·S) (attached shadows clamp to the ambient level; cast shadows
/// are not modelled). `normals` holds unit xyz (camera space) with optional validity A; invalid
/// pixels give 0. The light is normalised first. Used to make test and benchmark images whose
/// true normals are known.
void render_lambertian(const ImageView& dst, const ConstImageView& normals, const Rect& region,
                       const LambertianOptions& options);

}  // namespace crease
