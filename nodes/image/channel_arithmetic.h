// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "nodes/image/image_view.h"

namespace crease {

struct ChannelArithmeticOptions {
  int channel = 0;  ///< the destination's channel that changes
};

/// dst(x, y, channel) ×= factor(x, y, 0) over `region`: a weight applied to one channel, such as a
/// mask × mix scaling a map's validity (A). Both views must cover `region`. Throws Processing
/// when dst lacks the channel.
void multiply_channel(const ImageView& dst, const ConstImageView& factor, const Rect& region,
                      const ChannelArithmeticOptions& options = {});

/// dst(x, y, channel) /= divisor(x, y, 0) over `region`: a photo's luminance over its albedo,
/// leaving the shading. IEEE division: 0 / 0 is NaN, which the nodes skip as an unknown pixel.
void divide_channel(const ImageView& dst, const ConstImageView& divisor, const Rect& region,
                    const ChannelArithmeticOptions& options = {});

/// How many pixels of `region` hold more than `threshold` in channel `channel` of `src` (NaN
/// counts as not more): the pixels a mask selects, the texels a bake saw.
std::int64_t count_above(const ConstImageView& src, const Rect& region, float threshold,
                         const ChannelArithmeticOptions& options = {});

}  // namespace crease
