// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/gradient_stream.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace crease {
namespace {

// Σ_t taps[t]·rows[t][x] for two sets of taps and rows: each sum in order t = 0, 1, ..., from 0,
// as image_gradient's definition reads. kTaps > 0 fixes the count: the tap loop unrolls and the
// column loop becomes the vector loop, with both sums in registers.
template <int kTaps>
void weighted_sums(int taps, const float* const* rows_a, const float* taps_a,
                   const float* const* rows_b, const float* taps_b, int width,
                   float* __restrict sum_a, float* __restrict sum_b) {
  const int n = kTaps > 0 ? kTaps : taps;
  for (int x = 0; x < width; ++x) {
    float a = 0, b = 0;
    for (int t = 0; t < n; ++t) {
      a += taps_a[t] * rows_a[t][x];
      b += taps_b[t] * rows_b[t][x];
    }
    sum_a[x] = a;
    sum_b[x] = b;
  }
}

// The fixed-count version for 2r + 1 taps, r = 1..7 (σ up to 7/3 px: GCC unrolls at most 16
// iterations completely); the general one, not vectorised, beyond.
GradientRows::WeightedSums weighted_sums_for(int taps) {
  constexpr GradientRows::WeightedSums kFixed[] = {
      weighted_sums<3>,  weighted_sums<5>,  weighted_sums<7>, weighted_sums<9>,
      weighted_sums<11>, weighted_sums<13>, weighted_sums<15>};
  const int radius = (taps - 1) / 2;
  return radius >= 1 && radius <= 7 ? kFixed[radius - 1] : weighted_sums<0>;
}

}  // namespace

// Wide strips, because each strip's row starts a new stream of reads which the hardware
// prefetcher must pick up again: 4096-pixel rows whole took 0.91× the time of 512-pixel strips.
// Central differences take rows of up to 10,900 columns of two channels whole, σ = 1 strips of
// 2,300 (as fast as 512 here).
int gradient_strip_width(const ImageGradientOptions& options, int channels) {
  constexpr std::size_t kRingBytes = std::size_t(256) << 10;
  const std::size_t column = std::size_t(2 * image_gradient_footprint(options) + 1) *
                             std::size_t(channels + (options.sigma > 0 ? 2 : 0)) * sizeof(float);
  return int(std::max<std::size_t>(64, kRingBytes / column));
}

GradientRows::GradientRows(const ImageGradientOptions& options, const Rect& bounds, int channels,
                           int max_width)
    : bounds_(bounds),
      radius_(image_gradient_footprint(options)),
      channels_(channels),
      max_width_((max_width + 15) / 16 * 16),  // GradientRow's arrays: a multiple of 16 long
      padded_(max_width_ + 2 * radius_),
      slots_(2 * radius_ + 1),
      gaussian_(options.sigma > 0),
      slot_size_(std::size_t(channels * padded_ + (gaussian_ ? 2 * max_width_ : 0))),
      ring_(std::size_t(slots_) * slot_size_),
      gx_(gaussian_ ? std::size_t(max_width_) : 0),
      gy_(gaussian_ ? std::size_t(max_width_) : 0),
      zeros_(gaussian_ ? 0 : std::size_t(max_width_)),
      fill_rows_(std::size_t(channels)),
      emit_rows_(std::size_t(channels)),
      taps_rows_(std::size_t(slots_)),
      other_rows_(std::size_t(slots_)),
      weighted_sums_(weighted_sums_for(slots_)) {
  if (!gaussian_) return;
  // Weights in double, rounded once to float taps.
  const double sigma = options.sigma;
  double sum = 0, moment = 0;
  std::vector<double> w;
  for (int i = -radius_; i <= radius_; ++i) {
    w.push_back(std::exp(-0.5 * double(i) * i / (sigma * sigma)));
    sum += w.back();
    moment += double(i) * i * w.back();
  }
  for (int i = -radius_; i <= radius_; ++i) {
    const double weight = w[std::size_t(i + radius_)];
    smooth_.push_back(float(weight / sum));
    slope_.push_back(float(i * weight / moment));
    rise_.push_back(-slope_.back());
  }
}

// Samples beyond the bounds take the nearest edge value (nodes/image/gradient.h).
void GradientRows::pad(float* values, int begin, int end, int width) const {
  std::fill(values, values + begin, values[begin]);
  std::fill(values + end, values + width + 2 * radius_, values[end - 1]);
}

// The row's slope along x and smoothed value: taps applied to the columns x − r .. x + r.
void GradientRows::horizontal(const float* values, float* slope, float* smooth, int width) {
  for (int t = 0; t < slots_; ++t) taps_rows_[std::size_t(t)] = values + t;
  weighted_sums_(slots_, taps_rows_.data(), slope_.data(), taps_rows_.data(), smooth_.data(), width,
                 slope, smooth);
}

// Across rows: the smoothed slope along x, and the slope along y of the smoothed values (with
// rise_, minus the slope: camera y runs up); rows beyond the bounds are the edge rows.
void GradientRows::gaussian_row(int y, int width) {
  for (int i = -radius_; i <= radius_; ++i) {
    const int slot = slot_of(std::clamp(y + i, bounds_.y0, bounds_.y1 - 1));
    taps_rows_[std::size_t(i + radius_)] = slope_x(slot);
    other_rows_[std::size_t(i + radius_)] = smooth_x(slot);
  }
  weighted_sums_(slots_, taps_rows_.data(), smooth_.data(), other_rows_.data(), rise_.data(), width,
                 gx_.data(), gy_.data());
}

// (I(x+1) − I(x−1)) / 2 inside the bounds, one-sided at their edges. The divisions by a distance
// of 1 or 2 are multiplications by its reciprocal, which is exact, so the same bits.
CentralDifferences GradientRows::central(int y, const Rect& tile) {
  const Rect& b = bounds_;
  CentralDifferences c{};
  c.center = channel(slot_of(y), 0) + 1;  // center[j]: column tile.x0 + j
  c.left = c.right = -1;
  for (const int x : {b.x0, b.x1 - 1}) {
    if (x < tile.x0 || x >= tile.x1) continue;
    const int left = std::max(x - 1, b.x0), right = std::min(x + 1, b.x1 - 1);
    const float gx =
        right > left ? (c.center[right - tile.x0] - c.center[left - tile.x0]) / float(right - left)
                     : 0.0f;
    (x == b.x0 ? c.left : c.right) = x - tile.x0;
    (x == b.x0 ? c.left_gx : c.right_gx) = gx;
  }
  const int up = std::max(y - 1, b.y0), down = std::min(y + 1, b.y1 - 1);
  if (down == up) {
    c.above = c.below = zeros_.data();
    c.inverse_dy = 0.0f;
  } else {
    c.above = channel(slot_of(up), 0) + 1;
    c.below = channel(slot_of(down), 0) + 1;
    c.inverse_dy = 1.0f / float(down - up);
  }
  return c;
}

}  // namespace crease
