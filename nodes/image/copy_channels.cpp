// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/copy_channels.h"

#include "nodes/image/parallel.h"

namespace crease {

void copy_channels(const ImageView& dst, const ConstImageView& src, const Rect& region,
                   const CopyChannelsOptions& options) {
  require_covers(dst, region, "copy_channels", "destination");
  require_covers(src, region, "copy_channels", "source");
  std::vector<int> map = options.source_channel;
  if (map.empty())
    for (int c = 0; c < dst.channels(); ++c) map.push_back(c < src.channels() ? c : -1);
  if (int(map.size()) != dst.channels())
    throw_processing("copy_channels: the channel map must name every destination channel");
  for (int s : map)
    if (s < -1 || s >= src.channels())
      throw_processing("copy_channels: the channel map names a channel the source lacks");

  // Gathered through a small buffer, so dst may be src (an in-place reorder).
  parallel_rows(region, [&](int y0, int y1) {
    std::vector<float> gathered(map.size());
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float* in = src.pixel(x, y);
        for (std::size_t c = 0; c < map.size(); ++c)
          gathered[c] = map[c] < 0 ? options.fill : in[map[c]];
        float* out = dst.pixel(x, y);
        for (std::size_t c = 0; c < map.size(); ++c) out[c] = gathered[c];
      }
  });
}

}  // namespace crease
