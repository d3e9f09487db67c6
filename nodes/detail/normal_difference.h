// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image_view.h"

namespace crease {

/// The widest high-pass, in pixels: a band of wrinkles 2048 px wide is a head turned, not detail,
/// and the filter's cost grows with the radius.
inline constexpr int kMaxHighpassRadius = 2048;

struct NormalDifferenceOptions {
  /// 0: no high-pass. R > 0: subtract from D its low-pass, a validity-weighted Gaussian of
  /// standard deviation σ = R/3 pixels truncated at R pixels (3σ), removing the slow drift that
  /// head pose and lighting put into a difference and keeping the wrinkle band. A sinusoid of
  /// period P keeps 1 − exp(−2π²σ²/P²) of its amplitude: 89% at P = R, 42% at P = 2R, 13% at
  /// P = 4R; a linear ramp is removed exactly wherever the filter window is fully valid. At most
  /// kMaxHighpassRadius.
  int highpass_radius = 0;
};

/// How many pixels beyond the region the expression and neutral views must hold for the result
/// to equal that of the whole image: the high-pass radius (0 without it). A host asks for its
/// region of interest padded by this much.
int normal_difference_footprint(const NormalDifferenceOptions& options);

/// A difference map (docs/conventions.md, "Vector images"): D = N_expression − N_neutral over
/// `region`.
///
/// - `expression`, `neutral`: normal maps, RGB = xyz (camera space: x right, y up, z toward the
///   camera), optional A = validity (soft values allowed; 1 when the view has 3 channels). Values
///   are subtracted as given, not renormalised.
/// - `mask` (optional; empty = 1): channel 0, soft, clamped to [0, 1]; it says where the detail
///   applies, not what is measured, so it does not weight the high-pass's low-pass.
/// - `dst` (≥ 4 channels, the first four written): RGB = D, A = v·mask with v = A_e·A_n (each
///   clamped to [0, 1]); RGBA = 0 where v = 0. v = 0 also where D is not finite (a NaN or
///   infinite component on either side).
///
/// With the high-pass, RGB = D − L, L = Σ_q g(q − p) v(q) D(q) / Σ_q g(q − p) v(q) (normalised
/// convolution, Knutsson & Westin 1993), q over the window within the sources' common bounds:
/// the filter reads up to normal_difference_footprint() pixels beyond `region`, never beyond
/// the sources, so tiles match the whole and the result is the same for any thread count.
/// Near the sources' edges and invalid holes the window is one-sided and a ramp leaves a residual
/// of its slope times the window's offset. `dst` must not share memory with the sources.
void normal_difference(const ImageView& dst, const ConstImageView& expression,
                       const ConstImageView& neutral, const ConstImageView& mask,
                       const Rect& region, const NormalDifferenceOptions& options = {});

}  // namespace crease
