// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image_view.h"

namespace crease {

struct BoxReduceOptions {
  int factor = 1;  ///< k: each output pixel covers k × k source pixels
  /// The source row of output row 0's block: block rows of output row y start at
  /// k·y + row_offset (a host whose rows run up aligns its blocks to its own origin this way).
  int row_offset = 0;
};

/// dst(x, y, c) = the mean over the k × k block of src at columns k·x … k·x + k − 1 and rows
/// k·y + row_offset … + k − 1 of src(·, ·, c), for the first four channels over `region`; source
/// pixels outside src's bounds count as 0, so a block half outside is darkened as a host's proxy
/// of the full-resolution result would be. Summed row by row from the block's first row, left to
/// right, then scaled by 1/k² (k = 1 copies exactly). dst and src need at least four channels.
void box_reduce(const ImageView& dst, const ConstImageView& src, const Rect& region,
                const BoxReduceOptions& options);

}  // namespace crease
