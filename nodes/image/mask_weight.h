// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image_view.h"

namespace crease {

struct MaskWeightOptions {
  float mix = 1.0f;  ///< scales the mask; in [0, 1]
};

/// dst(x, y, 0) = mix · clamp(mask(x, y, 0), 0, 1) over `region`: the per-pixel weight a mask
/// input and a mix give an operation. Where the mask does not reach the weight is 0; with no
/// mask at all (an empty view) it is mix everywhere.
void mask_weight(const ImageView& dst, const ConstImageView& mask, const Rect& region,
                 const MaskWeightOptions& options = {});

}  // namespace crease
