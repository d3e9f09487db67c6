// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/bilateral_normals.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "nodes/image/parallel.h"

namespace crease {

int bilateral_normals_footprint(const BilateralNormalsOptions& options) {
  // Clamped (before the conversion, which would overflow) so that a host asking for the
  // footprint of options the filter will reject gets a number, not undefined behaviour.
  const float sigma = std::clamp(options.spatial_sigma, 0.0f, float(kMaxBilateralRadius));
  return std::clamp(options.radius > 0 ? options.radius : int(std::ceil(2.5f * sigma)), 0,
                    int(2.5f * kMaxBilateralRadius));
}

void bilateral_normals(const ImageView& dst, const ConstImageView& normals, const Rect& region,
                       const BilateralNormalsOptions& options) {
  require_covers(dst, region, "bilateral_normals", "destination");
  require_covers(normals, region, "bilateral_normals", "normals");
  if (dst.channels() < 4 || normals.channels() < 4)
    throw_processing("bilateral_normals: normal maps need four channels");
  if (!(options.spatial_sigma > 0) || !(options.spatial_sigma <= kMaxBilateralRadius) ||
      options.radius < 0 || options.radius > kMaxBilateralRadius)
    throw_bad_input(fmt::format(
        "bilateral_normals: the spatial sigma and the radius must be positive numbers of pixels, "
        "at most {}",
        kMaxBilateralRadius));
  if (!(options.range_sigma_deg >= 0) || !(options.guide_sigma > 0))
    throw_bad_input("bilateral_normals: range sigmas must be positive");
  const bool guided = !options.guide.empty();
  if (guided) require_covers(options.guide, region, "bilateral_normals", "guide");

  const int r = bilateral_normals_footprint(options);
  const Rect& b = normals.bounds();
  // The Gaussian is separable: one table of 2r + 1 weights serves both axes (a square table
  // would hold (2r + 1)² of them, 25 MB at r = 1250).
  std::vector<float> spatial;
  for (int d = -r; d <= r; ++d)
    spatial.push_back(
        std::exp(-0.5f * float(d * d) / (options.spatial_sigma * options.spatial_sigma)));
  const bool ranged = options.range_sigma_deg > 0 && std::isfinite(options.range_sigma_deg);
  const double chord = 2 * std::sin(options.range_sigma_deg * std::numbers::pi / 360.0);
  const float range_scale = ranged ? float(-0.5 / (chord * chord)) : 0.0f;
  const float guide_scale = -0.5f / (options.guide_sigma * options.guide_sigma);

  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float* centre = normals.pixel(x, y);
        float* out = dst.pixel(x, y);
        if (!(centre[3] > 0.5f)) {
          for (int c = 0; c < 4; ++c) out[c] = centre[c];
          continue;
        }
        const float g0 = guided ? options.guide.pixel(x, y)[0] : 0.0f;
        float sx = 0, sy = 0, sz = 0;
        // The window is clipped to the bounds rather than clamped: a repeated edge pixel would
        // only re-weigh the border. Clipped before the loops, so a radius far beyond the image
        // costs what the image holds, not (2r + 1)² tests.
        const int qy0 = std::max(y - r, b.y0), qy1 = std::min(y + r + 1, b.y1);
        const int qx0 = std::max(x - r, b.x0), qx1 = std::min(x + r + 1, b.x1);
        for (int qy = qy0; qy < qy1; ++qy)
          for (int qx = qx0; qx < qx1; ++qx) {
            const float* q = normals.pixel(qx, qy);
            if (!(q[3] > 0.5f)) continue;
            float exponent = 0;
            if (ranged) {
              const float ex = q[0] - centre[0], ey = q[1] - centre[1], ez = q[2] - centre[2];
              exponent += range_scale * (ex * ex + ey * ey + ez * ez);
            }
            if (guided) {
              if (!options.guide.bounds().contains(qx, qy)) continue;
              const float dg = options.guide.pixel(qx, qy)[0] - g0;
              if (!std::isfinite(dg)) continue;
              exponent += guide_scale * dg * dg;
            }
            const float w = spatial[std::size_t(qx - x + r)] * spatial[std::size_t(qy - y + r)] *
                            std::exp(exponent);
            sx += w * q[0];
            sy += w * q[1];
            sz += w * q[2];
          }
        const float length = std::sqrt(sx * sx + sy * sy + sz * sz);
        if (length > 0 && std::isfinite(length)) {
          out[0] = sx / length;
          out[1] = sy / length;
          out[2] = sz / length;
          out[3] = centre[3];
        } else {
          for (int c = 0; c < 4; ++c) out[c] = centre[c];
        }
      }
  });
}

}  // namespace crease
