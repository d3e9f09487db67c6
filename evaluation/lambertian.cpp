// SPDX-License-Identifier: Apache-2.0
#include "evaluation/lambertian.h"

#include <algorithm>

#include <Eigen/Geometry>

#include "nodes/image/parallel.h"

namespace crease {

void render_lambertian(const ImageView& dst, const ConstImageView& normals, const Rect& region,
                       const LambertianOptions& options) {
  require_covers(dst, region, "render_lambertian", "destination");
  require_covers(normals, region, "render_lambertian", "normals");
  if (normals.channels() < 3) throw_processing("render_lambertian: normals need three channels");
  if (!(options.light.norm() > 0))
    throw_processing("render_lambertian: the light has no direction");
  const Eigen::Vector3f s = options.light.normalized();
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float* n = normals.pixel(x, y);
        bool valid = normals.channels() < 4 || n[3] > 0.5f;
        float shade = n[0] * s.x() + n[1] * s.y() + n[2] * s.z();
        dst.pixel(x, y)[0] =
            valid ? options.ambient + options.albedo * std::max(0.0f, shade) : 0.0f;
      }
  });
}

}  // namespace crease
