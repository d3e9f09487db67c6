// SPDX-License-Identifier: Apache-2.0
#include "evaluation/parametric_mesh.h"

#include <array>
#include <cmath>
#include <numbers>

namespace crease {

Mesh grid_mesh(const Surface& surface, int n, const Eigen::Vector2d& uv0,
               const Eigen::Vector2d& uv1) {
  Mesh mesh;
  auto vertex = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2d local(double(i) / n, double(j) / n);
      mesh.positions.push_back(surface(local));
      mesh.uvs.push_back(uv0 + local.cwiseProduct(uv1 - uv0));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      mesh.face_sizes.push_back(4);
      for (int c : {vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1)}) {
        mesh.position_indices.push_back(c);
        mesh.uv_indices.push_back(c);
      }
    }
  return mesh;
}

Eigen::Vector3d sphere_point(const Eigen::Vector2d& uv, double radius) {
  const double phi = 2 * std::numbers::pi * (uv.x() - 0.5), theta = std::numbers::pi * (1 - uv.y());
  return radius * Eigen::Vector3d(std::sin(theta) * std::sin(phi), std::cos(theta),
                                  std::sin(theta) * std::cos(phi));
}

Mesh uv_sphere(double radius, int rings, int segments) {
  Mesh mesh;
  // Positions: the south pole, rings 1 ... rings − 1 of `segments` each, the north pole.
  mesh.positions.push_back(sphere_point({0, 0}, radius));
  for (int j = 1; j < rings; ++j)
    for (int s = 0; s < segments; ++s)
      mesh.positions.push_back(sphere_point({double(s) / segments, double(j) / rings}, radius));
  mesh.positions.push_back(sphere_point({0, 1}, radius));
  auto position = [&](int s, int j) {
    if (j == 0) return 0;
    if (j == rings) return mesh.vertex_count() - 1;
    return 1 + (j - 1) * segments + s % segments;
  };
  for (int j = 0; j <= rings; ++j)
    for (int s = 0; s <= segments; ++s)
      mesh.uvs.emplace_back(double(s) / segments, double(j) / rings);
  auto uv = [&](int s, int j) { return j * (segments + 1) + s; };
  for (int j = 0; j < rings; ++j)
    for (int s = 0; s < segments; ++s) {
      std::vector<std::array<int, 2>> corners{{s, j}, {s + 1, j}, {s + 1, j + 1}, {s, j + 1}};
      if (j == 0) corners.erase(corners.begin() + 1);        // one south-pole corner
      if (j == rings - 1) corners.erase(corners.end() - 2);  // one north-pole corner
      mesh.face_sizes.push_back(int(corners.size()));
      for (const auto& [cs, cj] : corners) {
        mesh.position_indices.push_back(position(cs, cj));
        mesh.uv_indices.push_back(uv(cs, cj));
      }
    }
  return mesh;
}

}  // namespace crease
