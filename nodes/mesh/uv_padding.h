// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image_view.h"

namespace crease {

/// The most rings of padding: a border far wider than any island's texture filtering reads, and
/// a bound on the passes (each is one sweep over the region).
inline constexpr int kMaxUvPadding = 4096;

struct UvPaddingOptions {
  int texels = 4;  ///< rings of padding around the measured texels, 0 to kMaxUvPadding; 0 copies
};

/// Dilates a UV-space vector map (RGB = a vector, A = validity, see nodes/mesh/uv_layout.h) into
/// the texels around it, so that bilinear and mip-mapped filtering near island borders read
/// plausible vectors instead of zeros (no seams).
///
/// Texels with A > 0 are the measured ones: copied unchanged. Every other texel is filled ring by
/// ring: in each of `texels` passes, an unfilled texel with filled 8-neighbours takes the mean of
/// their RGB (as filled at the previous pass). Padded texels keep A = 0, so a renderer filtering
/// RGB sees no seam while A still says which texels hold a measurement; texels beyond the rings
/// keep RGB = 0, A = 0. Padding also reaches into unmeasured texels inside islands (occluded or
/// back-facing parts), from their measured borders.
///
/// `dst` (≥ 4 channels, the first four written) over `region`; `src` must cover `region` and is
/// read up to `texels` beyond it (never beyond its bounds), so tiles give the same bits as the
/// whole and the result is the same for any thread count. `dst` must not share memory with
/// `src`. Throws a BadInput Error for `texels` outside 0 to kMaxUvPadding.
void pad_uv_islands(const ImageView& dst, const ConstImageView& src, const Rect& region,
                    const UvPaddingOptions& options = {});

}  // namespace crease
