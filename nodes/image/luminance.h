// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>

#include "nodes/image/image_view.h"

namespace crease {

struct LuminanceOptions {
  /// Weights of R, G, B: the working space's luma (ACEScg: 0.2722, 0.6741, 0.0537; see
  /// ColourConfig::luma()). The source must already be in that space, linear.
  std::array<float, 3> weights{0.2722287168f, 0.6740817658f, 0.0536895174f};
};

/// dst(x, y, 0) = Σ_c w_c src(x, y, c) over `region`; a one- or two-channel source is grey
/// already and is copied. dst has one channel (or more: only channel 0 is written).
void luminance(const ImageView& dst, const ConstImageView& src, const Rect& region,
               const LuminanceOptions& options = {});

}  // namespace crease
