// SPDX-License-Identifier: Apache-2.0
#include "nodes/detail/normal_difference.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "nodes/image/parallel.h"

namespace crease {

namespace {

constexpr const char* kOp = "normal_difference";

float unit_clamp(float v) {
  return v > 0 ? (v < 1 ? v : 1.0f) : 0.0f;  // NaN gives 0
}

float validity(const ConstImageView& view, const float* p) {
  return view.channels() < 4 ? 1.0f : unit_clamp(p[3]);
}

/// D at one pixel (0 where invalid) and its validity v = A_e·A_n, as out[0..2] and out[3].
void difference(const ConstImageView& expression, const ConstImageView& neutral, int x, int y,
                float* out) {
  const float* e = expression.pixel(x, y);
  const float* n = neutral.pixel(x, y);
  float d[3];
  for (int c = 0; c < 3; ++c) d[c] = e[c] - n[c];
  // A non-finite component on either side (or a difference that overflows) makes D meaningless:
  // the pixel is invalid, not a valid NaN for every later step to spread.
  const bool finite = std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]);
  const float v = finite ? validity(expression, e) * validity(neutral, n) : 0.0f;
  for (int c = 0; c < 3; ++c) out[c] = v > 0 ? d[c] : 0.0f;
  out[3] = v;
}

/// g(k) = exp(−k²/2σ²), σ = R/3, for k = −R..R.
std::vector<float> gaussian_taps(int radius) {
  std::vector<float> taps(std::size_t(2 * radius + 1));
  const double sigma = radius / 3.0;
  for (int k = -radius; k <= radius; ++k)
    taps[std::size_t(k + radius)] = float(std::exp(-0.5 * k * k / (sigma * sigma)));
  return taps;
}

/// Horizontal pass of the low-pass for one source row: h(x) = Σ_k g(k) w(x + k), x over the
/// region's columns, k rising over the taps whose pixel lies inside `src`. Each value depends on
/// its own (x, y) and the source bounds only, so every tiling computes the same bits; the loop
/// runs tap by tap over the whole row so that it vectorises.
void horizontal_pass(const ConstImageView& expression, const ConstImageView& neutral,
                     const Rect& src, const Rect& region, const std::vector<float>& taps, int y,
                     std::vector<float>& weighted, float* h) {
  const int radius = int(taps.size() / 2);
  const int cx0 = std::max(region.x0 - radius, src.x0), cx1 = std::min(region.x1 + radius, src.x1);
  for (int x = cx0; x < cx1; ++x) {
    float* w = &weighted[std::size_t(x - cx0) * 4];  // v·Dx, v·Dy, v·Dz, v
    difference(expression, neutral, x, y, w);
    for (int c = 0; c < 3; ++c) w[c] *= w[3];
  }
  std::fill_n(h, std::size_t(region.width()) * 4, 0.0f);
  for (int k = -radius; k <= radius; ++k) {
    // The columns whose tap k lands inside the source.
    const int x0 = std::max(region.x0, cx0 - k), x1 = std::min(region.x1, cx1 - k);
    if (x0 >= x1) continue;
    const float g = taps[std::size_t(k + radius)];
    const float* w = &weighted[std::size_t(x0 + k - cx0) * 4];
    float* out = h + std::size_t(x0 - region.x0) * 4;
    const std::size_t n = std::size_t(x1 - x0) * 4;
    for (std::size_t i = 0; i < n; ++i) out[i] += g * w[i];
  }
}

void plain_rows(const ImageView& dst, const ConstImageView& expression,
                const ConstImageView& neutral, const ConstImageView& mask, const Rect& region,
                int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) {
      float d[4];
      difference(expression, neutral, x, y, d);
      float* out = dst.pixel(x, y);
      for (int c = 0; c < 3; ++c) out[c] = d[c];
      out[3] = mask.empty() ? d[3] : d[3] * unit_clamp(mask.pixel(x, y)[0]);
    }
}

/// Rows [y0, y1) with the high-pass. Horizontal passes of the rows within R of the output row
/// live in a ring of 2R + 1 rows, each computed once per band.
void highpass_rows(const ImageView& dst, const ConstImageView& expression,
                   const ConstImageView& neutral, const ConstImageView& mask, const Rect& region,
                   const Rect& src, const std::vector<float>& taps, int y0, int y1) {
  const int radius = int(taps.size() / 2);
  const std::size_t row_floats = std::size_t(region.width()) * 4;
  std::vector<float> ring(row_floats * taps.size());
  std::vector<float> weighted(std::size_t(region.width() + 2 * radius) * 4);
  auto ring_row = [&](int y) {
    return ring.data() +
           std::size_t((y % int(taps.size()) + int(taps.size())) % int(taps.size())) * row_floats;
  };
  std::vector<float> low(row_floats);
  int next = std::max(y0 - radius, src.y0);  // the first source row not yet in the ring
  for (int y = y0; y < y1; ++y) {
    const int ry0 = std::max(y - radius, src.y0), ry1 = std::min(y + radius + 1, src.y1);
    for (; next < ry1; ++next)
      horizontal_pass(expression, neutral, src, region, taps, next, weighted, ring_row(next));
    // Vertical pass, row by row over the window (rising), so it vectorises along the row.
    std::fill(low.begin(), low.end(), 0.0f);
    for (int ry = ry0; ry < ry1; ++ry) {
      const float g = taps[std::size_t(ry - y + radius)];
      const float* h = ring_row(ry);
      for (std::size_t i = 0; i < row_floats; ++i) low[i] += g * h[i];
    }
    for (int x = region.x0; x < region.x1; ++x) {
      const float* l = &low[std::size_t(x - region.x0) * 4];
      float d[4];
      difference(expression, neutral, x, y, d);
      const float v = d[3];
      float* out = dst.pixel(x, y);
      // l[3] ≥ g(0)² v > 0 wherever v > 0: the pixel itself is in its window.
      for (int c = 0; c < 3; ++c) out[c] = v > 0 ? d[c] - l[c] / l[3] : 0.0f;
      out[3] = mask.empty() ? v : v * unit_clamp(mask.pixel(x, y)[0]);
    }
  }
}

}  // namespace

int normal_difference_footprint(const NormalDifferenceOptions& options) {
  return std::max(0, options.highpass_radius);
}

void normal_difference(const ImageView& dst, const ConstImageView& expression,
                       const ConstImageView& neutral, const ConstImageView& mask,
                       const Rect& region, const NormalDifferenceOptions& options) {
  require_covers(dst, region, kOp, "destination");
  require_covers(expression, region, kOp, "expression");
  require_covers(neutral, region, kOp, "neutral");
  if (!mask.empty()) require_covers(mask, region, kOp, "mask");
  if (dst.channels() < 4)
    throw_processing(fmt::format("{}: the destination needs 4 channels", kOp));
  if (expression.channels() < 3 || neutral.channels() < 3)
    throw_processing(fmt::format("{}: normal maps need 3 channels (xyz)", kOp));
  if (options.highpass_radius < 0 || options.highpass_radius > kMaxHighpassRadius)
    throw_bad_input(fmt::format("{}: the high-pass radius is {}; it must be 0 (off) to {}", kOp,
                                options.highpass_radius, kMaxHighpassRadius));

  if (options.highpass_radius == 0) {
    parallel_rows(region, [&](int y0, int y1) {
      plain_rows(dst, expression, neutral, mask, region, y0, y1);
    });
    return;
  }
  const Rect src = intersect(expression.bounds(), neutral.bounds());
  const std::vector<float> taps = gaussian_taps(options.highpass_radius);
  parallel_rows(region, [&](int y0, int y1) {
    highpass_rows(dst, expression, neutral, mask, region, src, taps, y0, y1);
  });
}

}  // namespace crease
