// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image_view.h"
#include "nodes/mesh/depth_buffer.h"

namespace crease {

/// A mesh's depth as its DepthBuffer's camera sees it: at the centre of each pixel of `region`
/// (image rows, top down, as the camera's pixels), the camera z (world units, along the
/// optical axis) where the pixel's ray meets the nearest triangle's plane
/// (DepthBuffer::intersect: perspective-correct); NaN where no triangle is seen. `dst` channel 0;
/// region must lie inside the camera's image (throws bad input otherwise).
void depth_map(const ImageView& dst, const DepthBuffer& buffer, const Rect& region);

}  // namespace crease
