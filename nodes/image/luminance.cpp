// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/luminance.h"

#include "nodes/image/parallel.h"

namespace crease {

void luminance(const ImageView& dst, const ConstImageView& src, const Rect& region,
               const LuminanceOptions& options) {
  require_covers(dst, region, "luminance", "destination");
  require_covers(src, region, "luminance", "source");
  const auto& w = options.weights;
  const bool grey = src.channels() < 3;
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float* p = src.pixel(x, y);
        dst.pixel(x, y)[0] = grey ? p[0] : w[0] * p[0] + w[1] * p[1] + w[2] * p[2];
      }
  });
}

}  // namespace crease
