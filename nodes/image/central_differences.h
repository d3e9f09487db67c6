// SPDX-License-Identifier: Apache-2.0
#pragma once

// Internal to nodes/: what the gradient engine (nodes/image/gradient_stream.h) hands its consumer
// for each output row. Plain data and two inline functions only, so that kernels compiled for
// another instruction set can include it (nodes/image/simd.h says why that needs care).

namespace crease {

/// Central differences (ImageGradientOptions::sigma = 0) of one output row, not yet evaluated, so
/// that a consumer can compute them where it uses them, in registers. For element x (column
/// x0 + x of the row):
///   ∂/∂x = (center[x + 1] − center[x − 1]) · 0.5, except at the columns `left` and `right`
///          (the source's first and last, −1 where not in this row), where it is `left_gx`,
///          `right_gx`: the one-sided difference nodes/image/gradient.h defines;
///   ∂/∂y = (above[x] − below[x]) · inverse_dy, with the rows above and below clamped to the
///          source's bounds (a source one row high gives rows of zeros).
/// central_dx() and central_dy() evaluate them one element at a time.
struct CentralDifferences {
  const float* above;
  const float* center;  ///< readable from element −1
  const float* below;
  float inverse_dy;
  int left, right;
  float left_gx, right_gx;
};

inline float central_dx(const CentralDifferences& c, int x) {
  return x == c.left    ? c.left_gx
         : x == c.right ? c.right_gx
                        : (c.center[x + 1] - c.center[x - 1]) * 0.5f;
}
inline float central_dy(const CentralDifferences& c, int x) {
  return (c.above[x] - c.below[x]) * c.inverse_dy;
}

/// One output row of a tile, as GradientRows hands it over: row y, columns [x0, x1), element
/// x − x0 of each array. Each array may be read (not written) up to the next multiple of 16
/// elements past x1 − x0 (the central differences' rows one more), so that a vector loop need not
/// peel its last pixels; what it reads there is unspecified.
struct GradientRow {
  int y, x0, x1;
  /// The Gaussian derivative (sigma > 0): ∂/∂x in the camera frame (x right) and ∂/∂y (y up:
  /// minus the derivative along rows). Null for central differences, which are `central`.
  const float* gx;
  const float* gy;
  CentralDifferences central;
  const float* const* channels;  ///< the caller's channels of row y, as filled
};

}  // namespace crease
