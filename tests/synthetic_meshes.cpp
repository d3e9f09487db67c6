// SPDX-License-Identifier: Apache-2.0
#include "tests/synthetic_meshes.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace crease::test {

void append_mesh(Mesh& a, const Mesh& b) {
  const int positions = a.vertex_count(), uvs = int(a.uvs.size()), normals = int(a.normals.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  a.uvs.insert(a.uvs.end(), b.uvs.begin(), b.uvs.end());
  a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
  a.face_sizes.insert(a.face_sizes.end(), b.face_sizes.begin(), b.face_sizes.end());
  for (int i : b.position_indices) a.position_indices.push_back(i + positions);
  for (int i : b.uv_indices) a.uv_indices.push_back(i + uvs);
  for (int i : b.normal_indices) a.normal_indices.push_back(i + normals);
}

Mesh cube_mesh(double half) {
  Mesh mesh;
  for (int i = 0; i < 8; ++i)
    mesh.positions.emplace_back(i & 1 ? half : -half, i & 2 ? half : -half, i & 4 ? half : -half);
  mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  // Bit 0 = +x, bit 1 = +y, bit 2 = +z; each face listed counter-clockwise from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& face : faces) {
    mesh.face_sizes.push_back(4);
    for (int c = 0; c < 4; ++c) {
      mesh.position_indices.push_back(face[c]);
      mesh.uv_indices.push_back(c);
    }
  }
  return mesh;
}

Eigen::Vector3d face_point(const Eigen::Vector2d& uv) {
  const double x = uv.x() - 0.5, y = uv.y() - 0.5;
  const double dome = 0.35 - 0.6 * (x * x + 0.8 * y * y);
  const double nose = 0.1 * std::exp(-(x * x / 0.01 + (y + 0.02) * (y + 0.02) / 0.03));
  const double brow = 0.03 * std::exp(-(y - 0.18) * (y - 0.18) / 0.006) * std::cos(3 * x);
  return {x, y, dome + nose + brow};
}

bool full_weight_around(const Image& back, int x, int y, int radius) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      if (!(back.at(x + dx, y + dy, 3) >= 0.999f)) return false;
  return true;
}

}  // namespace crease::test
