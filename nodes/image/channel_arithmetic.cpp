// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/channel_arithmetic.h"

#include <atomic>

#include <fmt/format.h>

#include "nodes/image/parallel.h"

namespace crease {
namespace {

void require_channel(const ConstImageView& view, int channel, const char* operation) {
  if (channel < 0 || channel >= view.channels())
    throw_processing(
        fmt::format("{}: channel {} of a {}-channel image", operation, channel, view.channels()));
}

template <class Op>
void combine_channel(const ImageView& dst, const ConstImageView& other, const Rect& region,
                     int channel, const char* operation, Op op) {
  require_covers(dst, region, operation, "destination");
  require_covers(other, region, operation, "source");
  require_channel(dst, channel, operation);
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        float& d = dst.pixel(x, y)[channel];
        d = op(d, other.pixel(x, y)[0]);
      }
  });
}

}  // namespace

void multiply_channel(const ImageView& dst, const ConstImageView& factor, const Rect& region,
                      const ChannelArithmeticOptions& options) {
  combine_channel(dst, factor, region, options.channel, "multiply_channel",
                  [](float d, float f) { return d * f; });
}

void divide_channel(const ImageView& dst, const ConstImageView& divisor, const Rect& region,
                    const ChannelArithmeticOptions& options) {
  combine_channel(dst, divisor, region, options.channel, "divide_channel",
                  [](float d, float f) { return d / f; });
}

std::int64_t count_above(const ConstImageView& src, const Rect& region, float threshold,
                         const ChannelArithmeticOptions& options) {
  require_covers(src, region, "count_above", "source");
  require_channel(src, options.channel, "count_above");
  // Each band's count is exact and the sum is an integer sum: the same total at any split.
  std::atomic<std::int64_t> total{0};
  parallel_rows(region, [&](int y0, int y1) {
    std::int64_t n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) n += src.pixel(x, y)[options.channel] > threshold;
    total += n;
  });
  return total;
}

}  // namespace crease
