// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/mask_weight.h"

#include <algorithm>

#include "nodes/image/parallel.h"

namespace crease {

void mask_weight(const ImageView& dst, const ConstImageView& mask, const Rect& region,
                 const MaskWeightOptions& options) {
  require_covers(dst, region, "mask_weight", "destination");
  const float m = options.mix;
  const Rect inside = mask.empty() ? Rect{} : intersect(region, mask.bounds());
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x)
        dst.pixel(x, y)[0] = mask.empty() ? m
                             : inside.contains(x, y)
                                 ? m * std::clamp(mask.pixel(x, y)[0], 0.0f, 1.0f)
                                 : 0.0f;
  });
}

}  // namespace crease
