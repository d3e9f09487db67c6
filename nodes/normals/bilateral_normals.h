// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image_view.h"

namespace crease {

inline constexpr int kMaxBilateralRadius = 16384;

struct BilateralNormalsOptions {
  /// Standard deviation of the spatial Gaussian, in pixels; the window reaches `radius` pixels
  /// each way (0: ceil(2.5 · spatial_sigma)). Both at most kMaxBilateralRadius: a window wider
  /// than any image filters nothing more, and its footprint would grow a host's request beyond
  /// reason.
  float spatial_sigma = 2.0f;
  int radius = 0;
  /// Range term on the normals, in degrees: a neighbour whose normal is this far from the centre's
  /// weighs e^(−1/2) of one that agrees (the weight is exp(−|N_p − N_q|² / 2c²) with c the chord
  /// 2 sin(σ/2) of this angle, so exact at σ and close for any angle below ~60°). 0: no range
  /// term on the normals (a plain Gaussian, unless a guide is given).
  float range_sigma_deg = 30.0f;
  /// Optional one-channel guide (e.g. the photo's intensity): pixels also weigh
  /// exp(−(g_p − g_q)² / 2·guide_sigma²), so edges the photo shows are kept even where the
  /// normals are too noisy to show them. guide_sigma is in the guide's units.
  ConstImageView guide;
  float guide_sigma = 0.05f;
};

/// Pixels beyond a region's edge that bilateral_normals reads.
int bilateral_normals_footprint(const BilateralNormalsOptions& options);

/// Edge-preserving smoothing of a normal map (bilateral filter, Tomasi & Manduchi, ICCV 1998;
/// joint/cross-bilateral with a guide, Petschnigg et al. and Eisemann & Durand, SIGGRAPH 2004):
/// dst(p) = normalize(Σ_q w_s(|p − q|) · w_r(N_p, N_q) · w_g(g_p, g_q) · N_q) over the valid q in
/// the window, over `region`.
///
/// `normals` and dst have 4 channels (unit xyz camera space, A validity). Invalid pixels
/// (A ≤ 0.5) are neither used nor changed: dst keeps their input values. `normals` (and the
/// guide) are read up to bilateral_normals_footprint() beyond the region, within their bounds;
/// a tile matches the whole image when they cover that. dst must not share memory with normals.
void bilateral_normals(const ImageView& dst, const ConstImageView& normals, const Rect& region,
                       const BilateralNormalsOptions& options);

}  // namespace crease
