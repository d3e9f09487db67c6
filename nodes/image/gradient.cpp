// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/gradient.h"

#include <cmath>

#include <fmt/format.h>

#include "nodes/image/gradient_stream.h"

namespace crease {

void require_valid(const ImageGradientOptions& options, const char* op) {
  if (!(options.sigma >= 0 && options.sigma <= kMaxGradientSigma))
    throw_bad_input(fmt::format("{}: the gradient's Gaussian sigma is {}; it must be 0 to {:g} px",
                                op, options.sigma, kMaxGradientSigma));
}

int image_gradient_footprint(const ImageGradientOptions& options) {
  require_valid(options, "image_gradient");
  return options.sigma > 0 ? int(std::ceil(3.0f * options.sigma)) : 1;
}

void image_gradient(const ImageView& dst, const ConstImageView& src, const Rect& region,
                    const ImageGradientOptions& options) {
  require_covers(dst, region, "image_gradient", "destination");
  require_covers(src, region, "image_gradient", "source");
  if (dst.channels() < 2) throw_processing("image_gradient: the destination needs two channels");
  require_valid(options, "image_gradient");
  // Strides in floats: a float view's strides are whole floats.
  const std::ptrdiff_t in_stride = src.pixel_stride() / std::ptrdiff_t(sizeof(float));
  const std::ptrdiff_t out_stride = dst.pixel_stride() / std::ptrdiff_t(sizeof(float));
  stream_gradient(
      options, src.bounds(), region, 1,
      [&](int y, int x0, int x1, float* const* rows) {
        const float* in = src.pixel(x0, y);
        for (int x = 0; x < x1 - x0; ++x) rows[0][x] = in[x * in_stride];
      },
      [&](const GradientRow& row) {
        float* out = dst.pixel(row.x0, row.y);
        for (int x = 0; x < row.x1 - row.x0; ++x) {
          out[x * out_stride] = row.gx ? row.gx[x] : central_dx(row.central, x);
          out[x * out_stride + 1] = row.gy ? row.gy[x] : central_dy(row.central, x);
        }
      });
}

}  // namespace crease
