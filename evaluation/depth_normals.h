// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image_view.h"

namespace crease {

struct DepthNormalsOptions {
  /// Size of a pixel in the depth's units (1: depth is in pixels, as for an orthographic height
  /// map sampled on the pixel grid).
  float pixel_size = 1.0f;
};

/// Normals of a height field z(x, y) (channel 0 of `depth`: height toward the camera, so larger
/// is nearer; orthographic): N = normalize(−∂z/∂x, −∂z/∂y, 1) in camera space (x right, y up),
/// with the derivatives by central differences between valid pixels (`mask` channel 0 > 0.5,
/// optional, and finite depth), one-sided where only one neighbour along an axis is valid.
/// Writes `normals` (4 channels, A = 1 valid) over `region`; a pixel that is masked out, not
/// finite or without a valid neighbour along some axis is invalid (xyz = 0, A = 0). Reads depth
/// and mask one pixel beyond the region, within depth's bounds.
void normals_from_depth(const ImageView& normals, const ConstImageView& depth,
                        const ConstImageView& mask, const Rect& region,
                        const DepthNormalsOptions& options = {});

}  // namespace crease
