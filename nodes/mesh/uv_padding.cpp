// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/uv_padding.h"

#include <array>
#include <vector>

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/image/parallel.h"

namespace crease {

void pad_uv_islands(const ImageView& dst, const ConstImageView& src, const Rect& region,
                    const UvPaddingOptions& options) {
  require_covers(dst, region, "UV padding", "destination");
  require_covers(src, region, "UV padding", "source");
  if (dst.channels() < 4 || src.channels() < 4)
    throw_processing("UV padding: needs RGBA images (RGB = vector, A = validity)");
  if (options.texels < 0 || options.texels > kMaxUvPadding)
    throw_bad_input(fmt::format("UV padding: {} texels; padding is 0 to {} texels", options.texels,
                                kMaxUvPadding));
  if (region.empty()) return;

  // Work on the region grown by the padding: a texel's result depends on the source within that
  // many texels, and the wrong values at the work area's edge travel inward one texel per pass,
  // so after the last pass they have not reached the region.
  const Rect work = intersect(region.padded(options.texels), src.bounds());
  const std::size_t width = std::size_t(work.width());
  auto index = [&](int x, int y) {
    return std::size_t(y - work.y0) * width + std::size_t(x - work.x0);
  };
  std::vector<std::array<float, 3>> rgb(std::size_t(work.area()));
  std::vector<char> filled(rgb.size());
  parallel_rows(work, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = work.x0; x < work.x1; ++x) {
        const float* p = src.pixel(x, y);
        const bool measured = p[3] > 0;
        filled[index(x, y)] = measured;
        rgb[index(x, y)] =
            measured ? std::array<float, 3>{p[0], p[1], p[2]} : std::array<float, 3>{0, 0, 0};
      }
  });

  std::vector<std::array<float, 3>> next_rgb = rgb;
  std::vector<char> next_filled = filled;
  for (int pass = 0; pass < options.texels; ++pass) {
    parallel_rows(work, [&](int y0, int y1) {
      for (int y = y0; y < y1; ++y)
        for (int x = work.x0; x < work.x1; ++x) {
          const std::size_t i = index(x, y);
          next_rgb[i] = rgb[i];
          next_filled[i] = filled[i];
          if (filled[i]) continue;
          std::array<double, 3> sum{0, 0, 0};
          int count = 0;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              if (!work.contains(x + dx, y + dy) || !filled[index(x + dx, y + dy)]) continue;
              const std::array<float, 3>& n = rgb[index(x + dx, y + dy)];
              for (int c = 0; c < 3; ++c) sum[std::size_t(c)] += n[std::size_t(c)];
              ++count;
            }
          if (count == 0) continue;
          for (int c = 0; c < 3; ++c)
            next_rgb[i][std::size_t(c)] = float(sum[std::size_t(c)] / count);
          next_filled[i] = 1;
        }
    });
    rgb.swap(next_rgb);
    filled.swap(next_filled);
  }

  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float* s = src.pixel(x, y);
        float* d = dst.pixel(x, y);
        const std::array<float, 3>& v = rgb[index(x, y)];
        const bool measured = s[3] > 0;
        d[0] = measured ? s[0] : v[0];
        d[1] = measured ? s[1] : v[1];
        d[2] = measured ? s[2] : v[2];
        d[3] = measured ? s[3] : 0.0f;
      }
  });
}

}  // namespace crease
