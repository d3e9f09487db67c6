// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image_view.h"

namespace crease {

/// The error images of an HDR viewer's comparison modes (tev's "absolute" and "relative"), per
/// channel c of the first `dst.channels()` channels, in the images' own (linear) units:
/// dst = |test − reference|. `dst`, `reference` and `test` must cover `region`, and both sources
/// must have at least dst.channels() channels. Throws Processing otherwise.
void absolute_difference(const ImageView& dst, const ConstImageView& reference,
                         const ConstImageView& test, const Rect& region);

/// dst = |test − reference| / (|reference| + epsilon): the error relative to the reference's
/// value, epsilon (> 0; 0.01 is tev's) keeping it finite where the reference is black. Throws as
/// absolute_difference() does, and for epsilon ≤ 0.
void relative_difference(const ImageView& dst, const ConstImageView& reference,
                         const ConstImageView& test, const Rect& region, float epsilon = 0.01f);

}  // namespace crease
