// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cstdint>

namespace crease {

/// A half-open rectangle of pixels, [x0, x1) × [y0, y1), like an EXR data window or an OFX RectI.
///
/// Pixel coordinates: x runs right and y runs *down*, the order rows are stored in EXR and PNG
/// files. (OpenFX bounds run y up; the plugin layer flips them when it wraps host memory.)
/// Coordinates are absolute, so an image whose data window starts at (10, 20) has pixels (10, 20)
/// ... and a region is meaningful across every image that covers it.
struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

  static constexpr Rect from_size(int width, int height) { return {0, 0, width, height}; }

  constexpr int width() const { return x1 - x0; }
  constexpr int height() const { return y1 - y0; }
  constexpr bool empty() const { return x1 <= x0 || y1 <= y0; }
  constexpr std::int64_t area() const {
    return empty() ? 0 : std::int64_t(width()) * std::int64_t(height());
  }
  constexpr bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  /// True when every pixel of `r` is inside; an empty `r` is inside everything.
  constexpr bool contains(const Rect& r) const {
    return r.empty() || (r.x0 >= x0 && r.x1 <= x1 && r.y0 >= y0 && r.y1 <= y1);
  }
  /// The same rectangle grown by `n` pixels on every side (shrunk for negative n).
  constexpr Rect padded(int n) const { return {x0 - n, y0 - n, x1 + n, y1 + n}; }

  friend constexpr bool operator==(const Rect&, const Rect&) = default;
};

/// The pixels both rectangles hold; empty rectangles compare by emptiness, not by coordinates.
constexpr Rect intersect(const Rect& a, const Rect& b) {
  Rect r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
  return r.empty() ? Rect{} : r;
}

}  // namespace crease
