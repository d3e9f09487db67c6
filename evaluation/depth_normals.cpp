// SPDX-License-Identifier: Apache-2.0
#include "evaluation/depth_normals.h"

#include <cmath>
#include <optional>

#include "nodes/image/parallel.h"

namespace crease {

void normals_from_depth(const ImageView& normals, const ConstImageView& depth,
                        const ConstImageView& mask, const Rect& region,
                        const DepthNormalsOptions& options) {
  require_covers(normals, region, "normals_from_depth", "normals");
  require_covers(depth, region, "normals_from_depth", "depth");
  const Rect read = intersect(region.padded(1), depth.bounds());
  if (!mask.empty()) require_covers(mask, read, "normals_from_depth", "mask");
  if (normals.channels() < 4) throw_processing("normals_from_depth: normals need four channels");
  if (!(options.pixel_size > 0) || !std::isfinite(options.pixel_size))
    throw_bad_input("normals_from_depth: the pixel size must be positive");

  const auto value = [&](int x, int y) -> std::optional<float> {
    if (!read.contains(x, y) || (!mask.empty() && !(mask.pixel(x, y)[0] > 0.5f)))
      return std::nullopt;
    const float z = depth.pixel(x, y)[0];
    return std::isfinite(z) ? std::optional<float>(z) : std::nullopt;
  };
  // Slope along one axis from the valid neighbours among (before, centre, after), per step.
  const auto slope = [&](std::optional<float> before, float centre,
                         std::optional<float> after) -> std::optional<float> {
    if (before && after) return (*after - *before) / (2 * options.pixel_size);
    if (after) return (*after - centre) / options.pixel_size;
    if (before) return (centre - *before) / options.pixel_size;
    return std::nullopt;
  };
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        float* out = normals.pixel(x, y);
        out[0] = out[1] = out[2] = out[3] = 0.0f;
        const std::optional<float> z = value(x, y);
        if (!z) continue;
        const std::optional<float> zx = slope(value(x - 1, y), *z, value(x + 1, y));
        // Rows run down, the camera's y up: ∂z/∂y is the slope toward the row above.
        const std::optional<float> zy = slope(value(x, y + 1), *z, value(x, y - 1));
        if (!zx || !zy) continue;
        const float length = std::sqrt(*zx * *zx + *zy * *zy + 1.0f);
        out[0] = -*zx / length;
        out[1] = -*zy / length;
        out[2] = 1.0f / length;
        out[3] = 1.0f;
      }
  });
}

}  // namespace crease
