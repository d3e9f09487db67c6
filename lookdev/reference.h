// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image.h"
#include "nodes/image/image_view.h"

namespace crease::lookdev {

/// How one render differs from the reference under the same camera and lighting.
struct LookdevDifference {
  /// relative_rmse() of the beauty's RGB, scene-linear ACEScg, over the pixels both cover.
  double relative_rmse = 0;
  /// psnr() (peak 1) and the mean LDR-ꟻLIP (flip(), flip_mean(), default viewing condition) of
  /// the beauty's RGB through the default display view (io/display_image.h), clamped to [0, 1].
  double psnr_db = 0, flip_mean = 0;
};

/// The per-pixel differences behind LookdevDifference, over the pixels both images cover.
struct LookdevDifferenceImages {
  Image absolute;  ///< |test − reference|, RGB, scene-linear ACEScg
  Image relative;  ///< |test − reference| / (|reference| + 0.01), RGB
  Image flip;      ///< the LDR-ꟻLIP map, one channel in [0, 1]
};

/// A reference beauty (≥ 3 channels, RGB first, scene-linear ACEScg: a reference variant's
/// render or a given image) made ready to compare against: its display-referred image is
/// computed once, for every render compared with it. The image must outlive this.
class LookdevReference {
 public:
  explicit LookdevReference(const ConstImageView& beauty);
  /// The difference between `test` and the reference, and with `images` its images. Throws
  /// Processing when they cover no common pixel.
  LookdevDifference compare(const ConstImageView& test,
                            LookdevDifferenceImages* images = nullptr) const;

 private:
  ConstImageView beauty_;
  Image display_;  ///< clamped display-referred RGB over the beauty's bounds
};

}  // namespace crease::lookdev
