// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "nodes/image/image.h"

namespace crease {

/// A tangent-space difference map as the normal it puts on a flat base: normalize((0, 0, 1) + D)
/// (the renderer's detail_normal(), nodes/detail/apply_detail.h) where the map is valid
/// (A > 0.5), invalid elsewhere.
Image detail_normals(const ConstImageView& detail);

/// An estimated detail map against the true one, as the normals each puts on a flat base.
struct DetailError {
  double error_deg = 0;      ///< mean angle between the estimate's and the truth's normals
  double no_detail_deg = 0;  ///< the same for no detail at all (the flat base itself)
  std::int64_t texels = 0;   ///< texels compared
};

/// Compares two tangent-space difference maps (RGB = D, A = validity) over the truth's bounds, on
/// the texels where the truth turns the normal by more than `wrinkle_deg` degrees (there is a
/// wrinkle to compare) and the estimate is valid (the bake saw the face).
DetailError detail_error(const ConstImageView& estimate, const ConstImageView& truth,
                         double wrinkle_deg);

}  // namespace crease
