// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "nodes/image/image_view.h"

namespace crease {

/// Agreement of two normal maps, in degrees, over the pixels valid in both.
struct AngularErrorStats {
  double mean_deg = 0, median_deg = 0, rms_deg = 0, max_deg = 0;
  double within_5_deg = 0;  ///< fraction of compared pixels with error below 5 degrees
  std::int64_t pixels = 0;  ///< pixels compared
};

/// Compares `estimate` with `truth` (normal maps: RGB = unit xyz, A = validity when present) over
/// `region`, on pixels where both are valid (A > 0.5) and `mask` (optional, channel 0 > 0.5) is
/// set. Vectors are normalised before the angle is taken. The sums are formed per row and added
/// in row order, so the result does not depend on the thread count.
AngularErrorStats angular_error(const ConstImageView& estimate, const ConstImageView& truth,
                                const Rect& region, const ConstImageView& mask = {});

}  // namespace crease
