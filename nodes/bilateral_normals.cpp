// SPDX-License-Identifier: Apache-2.0
#include "nodes/bilateral_normals.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "nodes/parallel.h"

namespace crease {

int bilateral_normals_footprint(const BilateralNormalsOptions& options) {
  return options.radius > 0 ? options.radius : int(std::ceil(2.5f * options.spatial_sigma));
}

void bilateral_normals(const ImageView& dst, const ConstImageView& normals, const Rect& region,
                       const BilateralNormalsOptions& options) {
  require_covers(dst, region, "bilateral_normals", "destination");
  require_covers(normals, region, "bilateral_normals", "normals");
  if (dst.channels() < 4 || normals.channels() < 4)
    throw_processing("bilateral_normals: normal maps need four channels");
  if (!(options.spatial_sigma > 0) || !std::isfinite(options.spatial_sigma) || options.radius < 0)
    throw_bad_input("bilateral_normals: the spatial sigma must be a positive number of pixels");
  if (!(options.range_sigma_deg >= 0) || !(options.guide_sigma > 0))
    throw_bad_input("bilateral_normals: range sigmas must be positive");
  const bool guided = !options.guide.empty();
  if (guided) require_covers(options.guide, region, "bilateral_normals", "guide");

  const int r = bilateral_normals_footprint(options);
  const Rect& b = normals.bounds();
  std::vector<float> spatial;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      spatial.push_back(std::exp(-0.5f * float(dx * dx + dy * dy) /
                                 (options.spatial_sigma * options.spatial_sigma)));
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
        std::size_t tap = 0;
        // The window is clipped to the bounds rather than clamped: a repeated edge pixel would
        // only re-weigh the border.
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx, ++tap) {
            const int qx = x + dx, qy = y + dy;
            if (!b.contains(qx, qy)) continue;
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
            const float w = spatial[tap] * std::exp(exponent);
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
