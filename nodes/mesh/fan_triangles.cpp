// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/fan_triangles.h"

#include <Eigen/Geometry>

namespace crease {

std::vector<MeshTriangle> fan_triangles(const Mesh& mesh) {
  std::vector<MeshTriangle> triangles;
  triangles.reserve(std::size_t(mesh.corner_count() - 2 * mesh.face_count()));
  int first = 0;
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int size = mesh.face_sizes[std::size_t(f)];
    for (int i = 1; i + 1 < size; ++i) triangles.push_back({{first, first + i, first + i + 1}, f});
    first += size;
  }
  return triangles;
}

Eigen::Vector3d area_normal(const Mesh& mesh, const MeshTriangle& triangle) {
  auto p = [&](int k) -> const Eigen::Vector3d& {
    return mesh.positions[std::size_t(mesh.position_indices[std::size_t(triangle.corners[k])])];
  };
  return (p(1) - p(0)).cross(p(2) - p(0));
}

}  // namespace crease
