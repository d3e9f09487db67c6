// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/box_reduce.h"

#include <cmath>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease::ofx {

int reduction_factor(RenderScale scale) {
  const double inverse = 1.0 / std::min(scale.x, scale.y);
  const int k = int(std::lround(inverse));
  if (k < 1 || std::abs(inverse - k) > 1e-6 || std::abs(scale.x - scale.y) > 1e-9)
    throw_bad_input(fmt::format(
        "render scale {} x {}: this node reads its maps at full resolution and reduces them by "
        "whole factors (scales 1, 1/2, 1/3, ...)",
        scale.x, scale.y));
  return k;
}

void box_reduce(const ImageView& dst, const Rect& region, int top, const ConstImageView& full,
                int full_top, int k) {
  const float weight = 1.0f / float(k * k);
  for (int row = region.y0; row < region.y1; ++row) {
    const int y = top - 1 - row;  // OpenFX pixel row at the render scale
    for (int x = region.x0; x < region.x1; ++x) {
      float sum[4] = {0, 0, 0, 0};
      for (int j = 0; j < k; ++j) {
        const int full_row = full_top - 1 - (k * y + k - 1 - j);  // top row first
        for (int i = 0; i < k; ++i) {
          const int fx = k * x + i;
          if (!full.bounds().contains(fx, full_row)) continue;
          const float* p = full.pixel(fx, full_row);
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
        }
      }
      float* d = dst.pixel(x, row);
      for (int c = 0; c < 4; ++c) d[c] = k == 1 ? sum[c] : weight * sum[c];
    }
  }
}

}  // namespace crease::ofx
