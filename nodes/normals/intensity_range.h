// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

/// The intensities shape from shading maps to C = 0 (shadow: ambient and black level) and C = 1
/// (a surface facing the light), in the units of the intensity (divided by the albedo, if any).
struct IntensityRange {
  float imin = 0.0f, imax = 1.0f;
  std::int64_t pixels = 0;  ///< pixels the estimate used
};

struct IntensityRangeOptions {
  /// Percentiles (0..100) of the masked intensities taken as Imin and Imax: robust to a few dark
  /// or clipped pixels, where the minimum and maximum are not.
  double low_percentile = 1.0, high_percentile = 99.0;
  /// Optional one-channel albedo map: the percentiles are of intensity / albedo, as
  /// shape_from_shading uses it.
  ConstImageView albedo;
};

/// Imin and Imax of the subject itself, from the percentiles of its finite intensities (channel 0)
/// inside `mask` (optional, channel 0 > 0.5) over `region`. Nearest-rank percentiles (the value of
/// rank round(p/100 · (n − 1)) in ascending order), so the result is one of the pixels' values
/// and independent of the thread count. Assumes the subject shows both a point facing the light
/// and one in shadow or at grazing light; the low percentile overestimates Imin when it does not
/// (under a frontal light the darkest 1% of a sphere is at C ≈ 0.1). Returns pixels = 0 and
/// leaves Imin = Imax = 0 when no pixel qualifies.
IntensityRange intensity_range(const ConstImageView& intensity, const ConstImageView& mask,
                               const Rect& region, const IntensityRangeOptions& options = {});

/// Imin and Imax from a photo of a matte sphere under the same light (and of the subject's albedo,
/// or Imax is in units of the sphere's albedo). Its silhouette (`mask`, channel 0 > 0.5; the whole
/// sphere must be visible, nothing else masked in) gives centre and radius (centroid, and
/// √(area/π)), so every pixel's normal is known; the least-squares fit of I = Imin + (Imax −
/// Imin)·(N·S) on the lit pixels (N·S > 0.05, away from the terminator, and inside 0.95 of the
/// radius, away from the rim's partial pixels) gives both ends, measured rather than taken from
/// extremes. Throws BadInput when the mask is not a usable sphere or the fit is not brighter
/// toward the light.
IntensityRange calibrate_sphere(const ConstImageView& intensity, const ConstImageView& mask,
                                const Rect& region, const Eigen::Vector3f& light);

/// Imax from a photo of a grey card turned to face the light (and of the subject's albedo): the
/// median of its intensities inside `mask` (optional). A card has one orientation, so it shows
/// one level; it says nothing about Imin. Throws BadInput when no pixel qualifies.
float calibrate_card(const ConstImageView& intensity, const ConstImageView& mask,
                     const Rect& region);

}  // namespace crease
