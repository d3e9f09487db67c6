// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/box_reduce.h"

#include "nodes/image/parallel.h"

namespace crease {

void box_reduce(const ImageView& dst, const ConstImageView& src, const Rect& region,
                const BoxReduceOptions& options) {
  require_covers(dst, region, "box_reduce", "destination");
  const int k = options.factor;
  if (k < 1) throw_processing("box_reduce: the factor must be at least 1");
  if (dst.channels() < 4 || src.channels() < 4)
    throw_processing("box_reduce: needs four channels in and out");
  const float weight = 1.0f / float(k * k);
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        float sum[4] = {0, 0, 0, 0};
        for (int j = 0; j < k; ++j) {
          const int sy = k * y + options.row_offset + j;
          for (int i = 0; i < k; ++i) {
            const int sx = k * x + i;
            if (!src.bounds().contains(sx, sy)) continue;
            const float* p = src.pixel(sx, sy);
            for (int c = 0; c < 4; ++c) sum[c] += p[c];
          }
        }
        float* d = dst.pixel(x, y);
        for (int c = 0; c < 4; ++c) d[c] = k == 1 ? sum[c] : weight * sum[c];
      }
  });
}

}  // namespace crease
