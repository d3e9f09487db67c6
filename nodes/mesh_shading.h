// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/fan_triangles.h"
#include "nodes/mesh.h"
#include "nodes/tangent_frame.h"

namespace crease {

/// Unit shading normals per corner (world space, out of the surface, `corners` as in
/// fan_triangles(): one per mesh corner). The mesh's own normals where it has them (normalised);
/// otherwise, and where a given normal is zero, the vertex normal: the angle-weighted mean of the
/// unit normals of the triangles around the position (Thürmer & Wüthrich, "Computing vertex
/// normals from polygonal facets", 1998), smooth across UV seams. Zero only at a position whose
/// triangles' normals cancel.
std::vector<Eigen::Vector3d> corner_normals(const Mesh& mesh,
                                            const std::vector<MeshTriangle>& triangles);

/// A mesh's smooth shading fields: for every fan triangle, its corners' positions, UVs, unit
/// normals and accumulated unit derivatives, which evaluate() interpolates at any point.
///
/// Accumulated derivatives follow Mikkelsen's tangent space (2008): each triangle's dP/du and
/// dP/dv (triangle_uv_derivatives) is made perpendicular to the corner's normal and normalised,
/// weighted by the triangle's angle at the corner, and summed over the triangle corners that
/// share the position, the UV, the normal and the UV orientation (mirrored triangles never mix);
/// the sums are normalised. tangent_frame() then applies Gram-Schmidt at the point itself.
class MeshShading {
 public:
  /// Throws BadInput, prefixed by `what` (the mesh's file), when mesh_problem() finds a fault or
  /// the mesh has no UVs (tangent space is defined by them).
  MeshShading(const Mesh& mesh, const std::string& what);

  struct Triangle {
    std::array<Eigen::Vector3d, 3> positions;
    std::array<Eigen::Vector2d, 3> uvs;
    std::array<Eigen::Vector3d, 3> normals;  ///< unit (or zero, see corner_normals)
    std::array<Eigen::Vector3d, 3> dp_du;    ///< unit accumulated dP/du direction (or zero)
    std::array<Eigen::Vector3d, 3> dp_dv;    ///< unit accumulated dP/dv direction (or zero)
    Eigen::Vector3d face_normal;             ///< unit geometric normal (zero: no area)
  };

  /// A point of the surface with its UV and tangent frame.
  struct Point {
    Eigen::Vector3d position;
    Eigen::Vector2d uv;
    TangentFrame frame;
  };

  const std::vector<Triangle>& triangles() const { return triangles_; }

  /// The point of triangle `t` with barycentric coordinates `b` (weights of corners 0, 1, 2,
  /// summing to 1): position and UV interpolated linearly, the frame from tangent_frame() on the
  /// interpolated normal (the face normal where the interpolation cancels) and derivatives.
  /// `t` must have area.
  Point evaluate(int t, const Eigen::Vector3d& b) const;

 private:
  std::vector<Triangle> triangles_;
};

}  // namespace crease
