// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <numbers>

#include "nodes/image/image_view.h"

namespace crease {

/// The pixels per degree of visual angle of the viewing condition ꟻLIP assumes by default: a
/// monitor 0.7 m wide showing 3840 pixels across, seen from 0.7 m, so one degree holds
/// 0.7 m · (3840 px / 0.7 m) · π / 180 ≈ 67.02 pixels (the default viewing condition of Andersson
/// et al. 2020 and of the authors' documentation).
inline constexpr double kFlipDefaultPixelsPerDegree =
    0.7 * (3840.0 / 0.7) * (std::numbers::pi / 180.0);

struct FlipOptions {
  /// How many pixels one degree of visual angle spans on the display the images are judged on;
  /// in (0, 1000]. It sets the width of every filter: the contrast sensitivity functions and the
  /// edge and point detectors are defined in degrees.
  double pixels_per_degree = kFlipDefaultPixelsPerDegree;
};

/// How many pixels beyond a region's edge flip() reads: the larger of the colour filter's radius
/// ceil(3 · sqrt(0.04 / (2π²)) · ppd) and the feature filters' radius ceil(3 · 0.5 · 0.082 · ppd)
/// (10 and 9 at the default 67 ppd). A host computing a tile must supply both images over the tile
/// grown by this much (clamped to the image) for the tile to match the whole image. Throws bad
/// input for a pixels_per_degree outside (0, 1000].
int flip_footprint(const FlipOptions& options = {});

/// LDR-ꟻLIP, the perceptual difference of Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström
/// and Fairchild, "ꟻLIP: A Difference Evaluator for Alternating Images", Proc. ACM Comput. Graph.
/// Interact. Tech. 3(2), article 15 (HPG 2020): dst(x, y, 0) in [0, 1] over `region`, 0 where the
/// images cannot be told apart when alternated on screen, 1 for the largest difference.
///
/// Inputs: channels 0..2 of `reference` and `test` are DISPLAY-REFERRED sRGB-encoded values in
/// [0, 1], the values a monitor is sent (values outside are clamped to [0, 1]). A linear render is
/// converted through the display view by the caller first; this function applies the sRGB
/// transfer function itself.
///
/// Per pixel, as the paper defines it (the constants and their sources are in flip.cpp):
/// - colour: sRGB → linear sRGB → XYZ (D65) → the opponent space YyCxCz; each channel filtered
///   by its contrast sensitivity function, a Gaussian (two for the blue–yellow channel) sampled in
///   degrees; back to linear sRGB, clamped to [0, 1], → CIELAB; the Hunt adjustment
///   (a*, b* scaled by L*/100); the HyAB distance |ΔL*| + ‖(Δa*, Δb*)‖; raised to 0.7 and mapped
///   to [0, 1] piecewise-linearly against the distance from green to blue (ΔEc).
/// - features: on the luminance Y/Yn of each image, edges (first derivative of a Gaussian) and
///   points (second derivative), ΔEf = (max(|‖e_r‖ − ‖e_t‖|, |‖p_r‖ − ‖p_t‖|) / √2)^0.5.
/// - ΔE = ΔEc^(1 − ΔEf) (0 where ΔEc is 0).
/// Every step is symmetric in the two images, so swapping them gives the same map.
///
/// Samples beyond an image's bounds take the nearest edge value. Both images need cover only
/// `region`; they are read up to flip_footprint() beyond it, within their own bounds. dst has at
/// least one channel (only channel 0 is written). Each output pixel is computed from the inputs
/// alone, so the result is the same bits at any thread count. Throws bad input for a
/// pixels_per_degree outside (0, 1000] and a processing error for an image with fewer than three
/// channels or one that does not cover `region`.
void flip(const ImageView& dst, const ConstImageView& reference, const ConstImageView& test,
          const Rect& region, const FlipOptions& options = {});

/// The mean of channel 0 of `flip_map` over `region` (the single number the ꟻLIP authors advise
/// for a summary): each row summed in double from left to right, the rows' sums added top to
/// bottom, so the result does not depend on the number of threads. Throws a processing error for
/// an empty region or a map that does not cover it.
double flip_mean(const ConstImageView& flip_map, const Rect& region);

}  // namespace crease
