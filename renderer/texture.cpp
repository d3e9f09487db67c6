// SPDX-License-Identifier: Apache-2.0
#include "renderer/texture.h"

#include <algorithm>

namespace crease::renderer {

BilinearSample sample_texture(const TextureMap& map, const Eigen::Vector2d& uv) {
  const Rect& b = map.image->bounds();
  const double u = std::clamp(uv.x(), 0.0, 1.0), v = std::clamp(uv.y(), 0.0, 1.0);
  return sample_bilinear(map.image->view(), {b.x0 + u * b.width(), b.y0 + (1 - v) * b.height()});
}

}  // namespace crease::renderer
