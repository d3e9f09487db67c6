// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/depth_map.h"

#include <limits>

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/image/parallel.h"

namespace crease {

void depth_map(const ImageView& dst, const DepthBuffer& buffer, const Rect& region) {
  const Camera& camera = buffer.camera();
  if (!Rect::from_size(camera.width, camera.height).contains(region))
    throw_bad_input(
        fmt::format("depth map: the region [{},{})x[{},{}) is not inside the "
                    "camera's {}x{} image",
                    region.x0, region.x1, region.y0, region.y1, camera.width, camera.height));
  require_covers(dst, region, "depth map", "output");
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const int t = buffer.triangle(x, y);
        dst.pixel(x, y)[0] =
            t < 0 ? std::numeric_limits<float>::quiet_NaN()
                  : float(buffer.intersect(t, Eigen::Vector2d(x + 0.5, y + 0.5)).depth);
      }
  });
}

}  // namespace crease
