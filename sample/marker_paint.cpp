// SPDX-License-Identifier: Apache-2.0
#include "sample/marker_paint.h"

#include <algorithm>
#include <cmath>

#include "nodes/mesh/uv_layout.h"

namespace crease::sample {

Image painted_albedo(const std::vector<FaceMarker>& markers, int size, const MarkerPaint& paint) {
  Image albedo(Rect::from_size(size, size), 4);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      float* p = albedo.pixel(i, j);
      for (int c = 0; c < 3; ++c) p[c] = float(paint.skin[std::size_t(c)]);
      p[3] = 1;
    }
  constexpr int kSamples = 4;
  const double e = 1e-5;
  auto subject = [](const Eigen::Vector2d& uv) {
    return subject_from_generic(generic_face_point(uv));
  };
  for (const FaceMarker& marker : markers) {
    const Eigen::Vector2d uv0 = vertex_uv(marker.vertex);
    Eigen::Matrix<double, 3, 2> jacobian;
    jacobian.col(0) =
        (subject(uv0 + Eigen::Vector2d(e, 0)) - subject(uv0 - Eigen::Vector2d(e, 0))) / (2 * e);
    jacobian.col(1) =
        (subject(uv0 + Eigen::Vector2d(0, e)) - subject(uv0 - Eigen::Vector2d(0, e))) / (2 * e);
    // The disc's UV footprint is within radius / (smallest stretch) of uv0; a texel of margin.
    const double reach =
        paint.radius / std::min(jacobian.col(0).norm(), jacobian.col(1).norm()) * 1.5 + 1.0 / size;
    const Eigen::Vector2d lo = uv_to_texel(uv0 + Eigen::Vector2d(-reach, reach), size);
    const Eigen::Vector2d hi = uv_to_texel(uv0 + Eigen::Vector2d(reach, -reach), size);
    const Rect box = intersect(albedo.bounds(), {int(std::floor(lo.x())), int(std::floor(lo.y())),
                                                 int(std::ceil(hi.x())), int(std::ceil(hi.y()))});
    for (int j = box.y0; j < box.y1; ++j)
      for (int i = box.x0; i < box.x1; ++i) {
        int inside = 0;
        for (int sy = 0; sy < kSamples; ++sy)
          for (int sx = 0; sx < kSamples; ++sx) {
            const Eigen::Vector2d uv((i + (sx + 0.5) / kSamples) / size,
                                     1 - (j + (sy + 0.5) / kSamples) / size);
            inside += (jacobian * (uv - uv0)).norm() < paint.radius;
          }
        if (inside == 0) continue;
        const double a = double(inside) / (kSamples * kSamples);
        float* p = albedo.pixel(i, j);
        for (int c = 0; c < 3; ++c)
          p[c] = float(a * paint.dot[std::size_t(c)] + (1 - a) * paint.skin[std::size_t(c)]);
      }
  }
  return albedo;
}

}  // namespace crease::sample
