// SPDX-License-Identifier: Apache-2.0
#include "renderer/subdivision_level.h"

#include <algorithm>
#include <cmath>

namespace crease::renderer {

int level_for_edge_length(const Mesh& mesh, const Camera& camera, double edge_px) {
  double longest = 0;
  for (const auto& [i, j] : mesh_edges(mesh)) {
    const Eigen::Vector3d& p = mesh.positions[std::size_t(i)];
    const Eigen::Vector3d& q = mesh.positions[std::size_t(j)];
    if (!(camera.to_camera(p).z() > 0 && camera.to_camera(q).z() > 0)) continue;
    const Eigen::Vector2d a = camera.project(p), b = camera.project(q);
    const Eigen::Vector2d low = a.cwiseMin(b), high = a.cwiseMax(b);
    if (high.x() < 0 || high.y() < 0 || low.x() > camera.width || low.y() > camera.height) continue;
    longest = std::max(longest, (a - b).norm());
  }
  if (!(longest > edge_px)) return 1;
  return std::clamp(int(std::ceil(std::log2(longest / edge_px))), 1, kMaxSubdivisionLevel);
}

}  // namespace crease::renderer
