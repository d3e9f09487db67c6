// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

#include "nodes/image/image_view.h"

namespace crease {

struct CopyChannelsOptions {
  /// Destination channel c takes source channel `source_channel[c]`, or `fill` where that is -1.
  /// Empty means channel c from channel c (the destination's channel count of them).
  std::vector<int> source_channel;
  float fill = 0.0f;
};

/// dst(x, y, c) = src(x, y, map[c]) over `region`: channel selection, reordering and padding
/// (RGB to RGBA, a layer out of a multi-channel EXR). Both views must cover `region`; dst may be
/// src.
void copy_channels(const ImageView& dst, const ConstImageView& src, const Rect& region,
                   const CopyChannelsOptions& options = {});

}  // namespace crease
