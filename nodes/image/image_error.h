// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image_view.h"

namespace crease {

/// Pixel-wise error measures between a reference and a test image over channels 0..2 (RGB), over
/// `region` and an optional mask.
///
/// Weights: with an empty mask every pixel of the region has weight 1; otherwise a pixel's weight
/// is clamp(mask(x, y, 0), 0, 1), and 0 where the mask does not reach (as mask_weight() gives).
///
/// Summation order: each row is summed in double from left to right, and the rows' sums are added
/// top to bottom, so a result does not depend on the number of threads.
///
/// All throw a processing error when an image has fewer than three channels or does not cover
/// `region`, and bad input when the region is empty or the weights sum to 0 (a mask that selects
/// nothing).

/// The weighted mean squared error over RGB: Σ w Σ_c (t_c − r_c)² / (3 Σ w), in the images' own
/// units squared.
double mean_squared_error(const ConstImageView& reference, const ConstImageView& test,
                          const Rect& region, const ConstImageView& mask = {});

/// The relative root-mean-square error sqrt(Σ w Σ_c (t_c − r_c)² / Σ w Σ_c r_c²): the RMS error
/// as a fraction of the reference's RMS value, for scene-linear values (for example linear
/// ACEScg renders), so it does not depend on exposure. 0 when both sums are 0; +infinity when
/// only the reference's is (a black reference and a test that is not).
double relative_rmse(const ConstImageView& reference, const ConstImageView& test,
                     const Rect& region, const ConstImageView& mask = {});

struct PsnrOptions {
  /// The largest value a pixel can have: 1.0 for display-referred values in [0, 1].
  double peak = 1.0;
};

/// The peak signal-to-noise ratio in decibels, 10 · log10(peak² / MSE) with MSE as
/// mean_squared_error(); +infinity for identical images. Throws bad input for a peak that is not
/// a finite number > 0.
double psnr(const ConstImageView& reference, const ConstImageView& test, const Rect& region,
            const ConstImageView& mask = {}, const PsnrOptions& options = {});

}  // namespace crease
