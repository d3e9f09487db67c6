// SPDX-License-Identifier: Apache-2.0
#pragma once

// Internal to nodes/: the streaming engine behind image_gradient and shape_from_shading.

#include <algorithm>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "nodes/image/central_differences.h"
#include "nodes/image/gradient.h"
#include "nodes/image/parallel.h"

namespace crease {

/// the gradient of nodes/image/gradient.h over one tile, computed row by row: each input row the
/// tile reads is filled once, its horizontal pass made once, and kept in a ring of 2·footprint + 1
/// rows until the last output row that reads it. So the working set is a few rows of the tile's
/// width (cache-sized), never an image, and a caller can fuse its own per-pixel work with the
/// gradient.
///
/// The caller's values come through `fill(y, x0, x1, rows)`: it writes rows[c][x − x0] for x in
/// [x0, x1) (the part of the tile's row, grown by the footprint, inside `bounds`) for each of its
/// `channels` channels; channel 0 is differentiated, the others travel with their row and come back
/// to `emit(const GradientRow&)` with the tile's output rows.
///
/// Every output pixel sees the same input values through the same arithmetic wherever the tile's
/// edges fall (the horizontal pass of a row does not depend on the tile's rows, and rows beyond
/// `bounds` are clamped ones, not the tile's), so tiles reproduce the whole image bit for bit.
class GradientRows {
 public:
  /// Two weighted sums of rows, element by element (gradient_stream.cpp).
  using WeightedSums = void (*)(int taps, const float* const* rows_a, const float* taps_a,
                                const float* const* rows_b, const float* taps_b, int width,
                                float* sum_a, float* sum_b);

  /// `bounds`: the source's extent, where reads are clamped. Tiles are at most `max_width` wide.
  GradientRows(const ImageGradientOptions& options, const Rect& bounds, int channels,
               int max_width);

  template <class Fill, class Emit>
  void run(const Rect& tile, Fill& fill, Emit& emit);

 private:
  int slot_of(int y) const { return (y - first_row_) % slots_; }
  float* channel(int slot, int c) { return &ring_[std::size_t(slot) * slot_size_ + c * padded_]; }
  // The horizontal pass of a slot's row (Gaussian only): slope along x, and smoothed value.
  float* slope_x(int slot) { return channel(slot, channels_); }
  float* smooth_x(int slot) { return channel(slot, channels_) + max_width_; }

  void pad(float* values, int begin, int end, int width) const;
  void horizontal(const float* values, float* slope, float* smooth, int width);
  CentralDifferences central(int y, const Rect& tile);
  void gaussian_row(int y, int width);

  Rect bounds_;
  int radius_, channels_, max_width_, padded_, slots_;
  bool gaussian_;
  // Taps k = −r..r: smoothing (unit sum), slope k·w(k) / Σ k² w(k), and minus the slope (the
  // derivative along camera y is minus the one along rows).
  std::vector<float> smooth_, slope_, rise_;
  std::size_t slot_size_;
  std::vector<float> ring_, gx_, gy_, zeros_;
  std::vector<float*> fill_rows_;
  std::vector<const float*> emit_rows_, taps_rows_, other_rows_;
  WeightedSums weighted_sums_;
  int first_row_ = 0;
};

template <class Fill, class Emit>
void GradientRows::run(const Rect& tile, Fill& fill, Emit& emit) {
  const int r = radius_, width = tile.width();
  // Buffer index 0 is column tile.x0 − r; the columns beyond bounds are padding.
  const int x0 = std::max(tile.x0 - r, bounds_.x0), x1 = std::min(tile.x1 + r, bounds_.x1);
  const int begin = x0 - (tile.x0 - r), end = x1 - (tile.x0 - r);
  first_row_ = std::max(tile.y0 - r, bounds_.y0);
  int next = first_row_;
  for (int y = tile.y0; y < tile.y1; ++y) {
    for (const int last = std::min(y + r, bounds_.y1 - 1); next <= last; ++next) {
      const int slot = slot_of(next);
      for (int c = 0; c < channels_; ++c) fill_rows_[std::size_t(c)] = channel(slot, c) + begin;
      fill(next, x0, x1, fill_rows_.data());
      if (gaussian_) {
        pad(channel(slot, 0), begin, end, width);
        horizontal(channel(slot, 0), slope_x(slot), smooth_x(slot), width);
      }
    }
    for (int c = 0; c < channels_; ++c) emit_rows_[std::size_t(c)] = channel(slot_of(y), c) + r;
    if (gaussian_) {
      gaussian_row(y, width);
      emit(GradientRow{y, tile.x0, tile.x1, gx_.data(), gy_.data(), {}, emit_rows_.data()});
    } else {
      emit(GradientRow{y, tile.x0, tile.x1, nullptr, nullptr, central(y, tile), emit_rows_.data()});
    }
  }
}

/// The widest strip of columns stream_gradient gives one engine: as wide as a ring of 256 KiB
/// allows, so that it stays in a core's L2.
int gradient_strip_width(const ImageGradientOptions& options, int channels);

/// Runs GradientRows over `region` in parallel: bands of rows, each in strips of columns, with one
/// engine (and its ring) per worker thread.
template <class Fill, class Emit>
void stream_gradient(const ImageGradientOptions& options, const Rect& bounds, const Rect& region,
                     int channels, Fill&& fill, Emit&& emit) {
  if (region.empty()) return;
  // Bands of at least 32 rows keep the rows re-read above and below a band a small share of the
  // work.
  constexpr int kBandRows = 64;
  const int strip = std::min(region.width(), gradient_strip_width(options, channels));
  tbb::enumerable_thread_specific<GradientRows> engines(
      [&] { return GradientRows(options, bounds, channels, strip); });
  parallel_rows(
      region,
      [&](int y0, int y1) {
        GradientRows& engine = engines.local();
        for (int x = region.x0; x < region.x1; x += strip)
          engine.run({x, y0, std::min(x + strip, region.x1), y1}, fill, emit);
      },
      kBandRows);
}

}  // namespace crease
