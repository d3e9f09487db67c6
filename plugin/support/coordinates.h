// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>

#include "nodes/image/rect.h"
#include "plugin/abi/ofx_core.h"

namespace crease::ofx {

// OpenFX has canonical coordinates (regions of definition and interest, spatial parameters:
// full-resolution, square-pixel units) and pixel coordinates (image bounds, render windows:
// pixel = canonical × render scale, with x also divided by the pixel aspect ratio). Both run y
// up. nodes/ sees images as rows running down (nodes/image/rect.h); the plug-in maps OpenFX pixel
// row y to node row `top − 1 − y`. Every image of one render uses the same `top`, so rows line up
// across clips: 0 for the per-pixel nodes (rows are then negative, which views allow), the
// image height where a node's output has a y-down frame of its own (a camera's, a file's).

struct RenderScale {
  double x = 1, y = 1;
};

/// The pixels covering a canonical rectangle (rounded outward).
inline OfxRectI to_pixels(const OfxRectD& r, RenderScale s, double par) {
  return {int(std::floor(r.x1 * s.x / par)), int(std::floor(r.y1 * s.y)),
          int(std::ceil(r.x2 * s.x / par)), int(std::ceil(r.y2 * s.y))};
}

inline OfxRectD to_canonical(const OfxRectI& r, RenderScale s, double par) {
  return {r.x1 * par / s.x, r.y1 / s.y, r.x2 * par / s.x, r.y2 / s.y};
}

/// Node rows of an OpenFX pixel rectangle.
inline Rect to_rows(const OfxRectI& r, int top) {
  return {r.x1, top - r.y2, r.x2, top - r.y1};
}
inline OfxRectI from_rows(const Rect& r, int top) {
  return {r.x0, top - r.y1, r.x1, top - r.y0};
}

inline OfxRectD grown(const OfxRectD& r, double dx, double dy) {
  return {r.x1 - dx, r.y1 - dy, r.x2 + dx, r.y2 + dy};
}

inline OfxRectD intersection(const OfxRectD& a, const OfxRectD& b) {
  OfxRectD r{std::max(a.x1, b.x1), std::max(a.y1, b.y1), std::min(a.x2, b.x2),
             std::min(a.y2, b.y2)};
  if (r.x2 <= r.x1 || r.y2 <= r.y1) return {0, 0, 0, 0};
  return r;
}

}  // namespace crease::ofx
