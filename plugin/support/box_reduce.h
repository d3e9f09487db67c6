// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image.h"
#include "plugin/support/coordinates.h"

namespace crease::ofx {

/// The integer factor k of a render scale 1/k (0.5 → 2): nodes that compute at full resolution
/// (from files) reduce by it. Throws BadInput for a scale that is not 1/k.
int reduction_factor(RenderScale scale);

/// `full` (4 channels, rows of full-resolution OpenFX pixels with top `full_top`) reduced by
/// `k` into `dst` over `region` (rows with top `top` at the render scale): each output pixel
/// the mean of the k × k full-resolution pixels it covers (0 where `full` has none), summed row by
/// row, left to right — the host's proxy of the full-resolution result.
void box_reduce(const ImageView& dst, const Rect& region, int top, const ConstImageView& full,
                int full_top, int k);

}  // namespace crease::ofx
