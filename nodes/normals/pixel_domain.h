// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <vector>

#include "nodes/image/rect.h"

namespace crease {

/// The pixels of a region that take part in one global solve (normal integration, shape-from-
/// shading refinement), numbered row by row, top row first: unknown k is pixel pixels()[k].
///
/// Neighbours are named in camera terms so that finite differences read like the calculus they
/// stand for: `up` is the row above (camera +y, since rows run down), `down` the row below.
class PixelDomain {
 public:
  struct Pixel {
    int x, y;
  };

  /// The pixels of `region` for which `inside(x, y)` is true.
  template <class Inside>
  PixelDomain(const Rect& region, Inside&& inside)
      : region_(region), index_(std::size_t(region.area()), -1) {
    for (int y = region.y0; y < region.y1; ++y)
      for (int x = region.x0; x < region.x1; ++x)
        if (inside(x, y)) {
          index_[slot(x, y)] = int(pixels_.size());
          pixels_.push_back({x, y});
        }
  }

  const Rect& region() const { return region_; }
  int size() const { return int(pixels_.size()); }
  const std::vector<Pixel>& pixels() const { return pixels_; }

  /// The unknown of pixel (x, y), or -1 when it is outside the domain (or the region).
  int index(int x, int y) const { return region_.contains(x, y) ? index_[slot(x, y)] : -1; }
  int right(int k) const { return index(pixels_[k].x + 1, pixels_[k].y); }
  int left(int k) const { return index(pixels_[k].x - 1, pixels_[k].y); }
  int up(int k) const { return index(pixels_[k].x, pixels_[k].y - 1); }
  int down(int k) const { return index(pixels_[k].x, pixels_[k].y + 1); }

  /// Connected components (4-neighbour), as one label per unknown, numbered from 0 in the order
  /// their first pixel appears; `count` receives the number of components.
  std::vector<int> components(int& count) const;

  /// The domain at half the resolution: coarse pixel (X, Y) covers the fine pixels (2X + i,
  /// 2Y + j), i, j ∈ {0, 1}, and is in it when one of them is in this domain.
  PixelDomain coarsened() const;
  /// The unknown of child i (= i_x + 2 i_y) of this domain's pixel k in `fine` (−1 if absent),
  /// where this domain is fine.coarsened().
  int child(const PixelDomain& fine, int k, int i) const {
    return fine.index(2 * pixels_[k].x + (i & 1), 2 * pixels_[k].y + (i >> 1));
  }

 private:
  std::size_t slot(int x, int y) const {
    return std::size_t(y - region_.y0) * std::size_t(region_.width()) + std::size_t(x - region_.x0);
  }

  Rect region_;
  std::vector<int> index_;
  std::vector<Pixel> pixels_;
};

/// Bilinear interpolation from a coarsened domain back to a fine pixel: the coarse pixels around
/// fine pixel (x, y) that are in `coarse`, with their weights normalised to sum to 1. Fine pixel
/// x sits at coarse coordinate (x + 0.5)/2 − 0.5; its parent is always among the pixels (with
/// weight at least 9/16 before normalisation), so the stencil is never empty.
struct Prolongation {
  std::array<int, 4> index{};
  std::array<double, 4> weight{};
  int count = 0;
};
Prolongation prolongation(const PixelDomain& coarse, int x, int y);

}  // namespace crease
