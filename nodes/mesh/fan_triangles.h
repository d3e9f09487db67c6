// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "nodes/mesh/mesh.h"

namespace crease {

/// One triangle of a fan-triangulated face. `corners` index the mesh's per-corner arrays
/// (position_indices, uv_indices, normal_indices), so a triangle keeps the face-varying UVs and
/// normals of the polygon it came from.
struct MeshTriangle {
  std::array<int, 3> corners;
  int face;
};

/// The triangles every triangle-based algorithm (normals, tangents, fit, bake) sees: face f with
/// corners c_0 ... c_{k-1} becomes (c_0, c_i, c_{i+1}) for i = 1 ... k − 2, faces in order. The
/// corner order, hence the orientation, is the face's. Exact for planar convex polygons; a
/// non-planar quad is split along its c_0–c_2 diagonal.
std::vector<MeshTriangle> fan_triangles(const Mesh& mesh);

/// (p1 − p0) × (p2 − p0) of `triangle`'s positions: out of the surface, twice its area long.
Eigen::Vector3d area_normal(const Mesh& mesh, const MeshTriangle& triangle);

}  // namespace crease
