// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image_view.h"

namespace crease {

/// The largest Gaussian sigma the gradient takes, in pixels: a 601-tap kernel, far wider than
/// any photo's noise calls for, and small enough that a footprint never overflows.
inline constexpr float kMaxGradientSigma = 100.0f;

struct ImageGradientOptions {
  /// 0: central differences. > 0: derivative of a Gaussian of this standard deviation, in pixels
  /// (smoothing before differencing, for noisy photos), truncated at 3 sigma. At most
  /// kMaxGradientSigma.
  float sigma = 0.0f;
};

/// Throws a BadInput Error, prefixed by `op`, unless sigma is finite and in [0,
/// kMaxGradientSigma]. Every function here checks it; a caller checks it to fail before reading.
void require_valid(const ImageGradientOptions& options, const char* op);

/// How many pixels beyond a region's edge the gradient reads: 1 for central differences,
/// ceil(3 sigma) for a Gaussian. A host computing a tile must supply the source over the tile
/// grown by this much (clamped to the image) for the tile to match the whole image. Throws as
/// require_valid.
int image_gradient_footprint(const ImageGradientOptions& options);

/// dst(x, y, 0..1) = (∂I/∂x, ∂I/∂y) of src channel 0 over `region`, in the camera frame (x right,
/// y UP), in intensity units per pixel: channel 1 is minus the derivative along the row index.
///
/// - Central differences: (I(x+1) − I(x−1)) / 2, with neighbours clamped to the source's bounds
///   and the difference divided by their actual distance (one-sided at the border).
/// - Gaussian: the Gaussian-weighted least-squares slope, Σ k w(k) I(x+k) / Σ k² w(k) along the
///   axis, Gaussian-smoothed across it (so a linear ramp gives its exact slope); samples beyond the
///   source's bounds take the nearest edge value.
///
/// src need cover only `region`; it is read up to image_gradient_footprint() beyond it, within
/// its own bounds. dst has at least two channels and must not share memory with src.
void image_gradient(const ImageView& dst, const ConstImageView& src, const Rect& region,
                    const ImageGradientOptions& options = {});

}  // namespace crease
