// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <span>
#include <vector>

#include "nodes/image/image_view.h"

namespace crease {

struct BlendDetailOptions {
  /// c_i, one per detail map, in the maps' order. Any finite values: keeping them on the simplex
  /// (c ≥ 0, Σ c = 1 with the neutral's share) is the solver's and the weights file's job; the
  /// neutral, whose detail is zero, has no map and so no entry here.
  std::vector<float> weights;
};

/// A synthesized difference map (the expression space's blend): over `region`,
/// RGB = Σ_i c_i D_i and A = min_i A_i over the maps with c_i ≠ 0 (A = 1 and RGB = 0 when there
/// are none: all the weight is on the neutral, whose detail is zero). A pixel where the sum is
/// not finite (a NaN or infinite input, or an overflow) is invalid: RGBA = 0.
///
/// `details`: n ≥ 0 difference maps (≥ 4 channels: RGB = D, A = validity), camera or tangent
/// space, all the same space. The minimum keeps a validity shared by every map as it is (a product
/// of n equal soft masks m would give mⁿ). Maps with c_i = 0 are not read. `dst` (≥ 4 channels,
/// four written) may be one of the maps.
///
/// Sums run over the maps in order, in float, the same way for every pixel, so tiles and thread
/// counts give the same bits. Streams every used map once per row with no temporaries: the speed
/// is the memory's (bench/bench_blend.cpp).
void blend_detail(const ImageView& dst, std::span<const ConstImageView> details, const Rect& region,
                  const BlendDetailOptions& options);

struct RegionalBlendOptions {
  /// weights[r][i]: c_{r,i}, the coefficient of map i in region r (one row per mask, one column
  /// per map). The same freedom as BlendDetailOptions::weights.
  std::vector<std::vector<float>> weights;
};

/// The regional blend: over `region`,
/// RGB = Σ_r m_r · Σ_i c_{r,i} D_i and A = Σ_r m_r · min_{i : c_{r,i} ≠ 0} A_i,
/// m_r = channel 0 of `masks[r]` clamped to [0, 1]. The masks are soft and should sum to 1 per
/// pixel (region_mask_sum_error() measures it): then a smooth mask blends neighbouring regions'
/// weights with no seam, and where every mask is 0 the result is RGBA = 0 (no region claims the
/// pixel). A region adds nothing where its mask is 0, not even a NaN, and costs nothing there. With
/// one mask that is 1 everywhere this is blend_detail. Same determinism, aliasing and reading rules
/// as blend_detail.
void blend_detail_regions(const ImageView& dst, std::span<const ConstImageView> details,
                          std::span<const ConstImageView> masks, const Rect& region,
                          const RegionalBlendOptions& options);

/// The largest |Σ_r m_r − 1| over the pixels of `region` where some mask is non-zero (m_r
/// clamped to [0, 1] as the blend reads them): how far the masks are from a partition of unity.
/// 0 for an empty set of masks.
double region_mask_sum_error(std::span<const ConstImageView> masks, const Rect& region);

}  // namespace crease
