// SPDX-License-Identifier: Apache-2.0
#include "nodes/image_gradient.h"

#include <cmath>
#include <vector>

#include "nodes/image.h"
#include "nodes/parallel.h"

namespace crease {
namespace {

void central_differences(const ImageView& dst, const ConstImageView& src, const Rect& region) {
  const Rect& b = src.bounds();
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      const int up = std::max(y - 1, b.y0), down = std::min(y + 1, b.y1 - 1);
      for (int x = region.x0; x < region.x1; ++x) {
        const int left = std::max(x - 1, b.x0), right = std::min(x + 1, b.x1 - 1);
        float* out = dst.pixel(x, y);
        out[0] = right > left
                     ? (src.pixel(right, y)[0] - src.pixel(left, y)[0]) / float(right - left)
                     : 0.0f;
        // Rows run down, the camera's y up: the derivative along y is minus the one along rows.
        out[1] =
            down > up ? (src.pixel(x, up)[0] - src.pixel(x, down)[0]) / float(down - up) : 0.0f;
      }
    }
  });
}

// Taps k = −r..r of the smoothing kernel (unit sum) and of the slope kernel k·w(k) / Σ k² w(k).
struct Kernels {
  int radius = 0;
  std::vector<float> smooth, slope;
};

Kernels gaussian_kernels(float sigma) {
  Kernels k;
  k.radius = int(std::ceil(3.0f * sigma));
  double sum = 0, moment = 0;
  std::vector<double> w;
  for (int i = -k.radius; i <= k.radius; ++i) {
    w.push_back(std::exp(-0.5 * double(i) * i / (double(sigma) * sigma)));
    sum += w.back();
    moment += double(i) * i * w.back();
  }
  for (int i = -k.radius; i <= k.radius; ++i) {
    k.smooth.push_back(float(w[std::size_t(i + k.radius)] / sum));
    k.slope.push_back(float(i * w[std::size_t(i + k.radius)] / moment));
  }
  return k;
}

void gaussian_derivative(const ImageView& dst, const ConstImageView& src, const Rect& region,
                         float sigma) {
  const Kernels k = gaussian_kernels(sigma);
  const Rect& b = src.bounds();
  const int r = k.radius;
  // Horizontal pass over the rows the vertical pass reads: per row, the slope along x and the
  // smoothed value. Each output depends only on its own row, so tiles reproduce the whole.
  const Rect rows{region.x0, std::max(region.y0 - r, b.y0), region.x1,
                  std::min(region.y1 + r, b.y1)};
  Image pass(rows, 2);
  parallel_rows(rows, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = rows.x0; x < rows.x1; ++x) {
        float slope = 0, smooth = 0;
        for (int i = -r; i <= r; ++i) {
          const float v = src.pixel(std::clamp(x + i, b.x0, b.x1 - 1), y)[0];
          slope += k.slope[std::size_t(i + r)] * v;
          smooth += k.smooth[std::size_t(i + r)] * v;
        }
        float* p = pass.pixel(x, y);
        p[0] = slope;
        p[1] = smooth;
      }
  });
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        float gx = 0, gy_down = 0;
        for (int i = -r; i <= r; ++i) {
          const float* p = pass.pixel(x, std::clamp(y + i, rows.y0, rows.y1 - 1));
          gx += k.smooth[std::size_t(i + r)] * p[0];
          gy_down += k.slope[std::size_t(i + r)] * p[1];
        }
        float* out = dst.pixel(x, y);
        out[0] = gx;
        out[1] = -gy_down;
      }
  });
}

}  // namespace

int image_gradient_footprint(const ImageGradientOptions& options) {
  return options.sigma > 0 ? int(std::ceil(3.0f * options.sigma)) : 1;
}

void image_gradient(const ImageView& dst, const ConstImageView& src, const Rect& region,
                    const ImageGradientOptions& options) {
  require_covers(dst, region, "image_gradient", "destination");
  require_covers(src, region, "image_gradient", "source");
  if (dst.channels() < 2) throw_processing("image_gradient: the destination needs two channels");
  if (!(options.sigma >= 0) || !std::isfinite(options.sigma))
    throw_bad_input("image_gradient: the Gaussian sigma must be a finite number ≥ 0");
  if (options.sigma > 0)
    gaussian_derivative(dst, src, region, options.sigma);
  else
    central_differences(dst, src, region);
}

}  // namespace crease
