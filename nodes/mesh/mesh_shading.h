// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/mesh/fan_triangles.h"
#include "nodes/mesh/mesh.h"
#include "nodes/mesh/tangent_frame.h"

namespace crease {

/// Unit shading normals per corner (world space, out of the surface, `corners` as in
/// fan_triangles(): one per mesh corner). The mesh's own normals where it has them (normalised);
/// otherwise, and where a given normal is zero, the vertex normal: the angle-weighted mean of the
/// unit normals of the triangles around the position (Thürmer & Wüthrich, "Computing vertex
/// normals from polygonal facets", 1998), smooth across UV seams. Zero only at a position whose
/// triangles' normals cancel.
std::vector<Eigen::Vector3d> corner_normals(const Mesh& mesh,
                                            const std::vector<MeshTriangle>& triangles);

/// A mesh's smooth shading fields: shading corners (a position with its UV, unit normal and
/// accumulated unit derivatives) and fan triangles that index them; evaluate() interpolates the
/// fields at any point of a triangle. Triangle corners that share the position, the UV, the normal
/// and the UV orientation share one shading corner, so neighbouring triangles read the same
/// records (a refined face of a million triangles keeps about 64 bytes per triangle).
///
/// Accumulated derivatives follow Mikkelsen's tangent space (2008): each triangle's dP/du and
/// dP/dv (triangle_uv_derivatives) is made perpendicular to the corner's normal and normalised,
/// weighted by the triangle's angle at the corner, and summed over the triangle corners that
/// share a shading corner (mirrored triangles never mix); the sums are normalised.
/// tangent_frame() then applies Gram-Schmidt at the point itself.
class MeshShading {
 public:
  /// Throws BadInput, prefixed by `what` (the mesh's file), when mesh_problem() finds a fault or
  /// the mesh has no UVs (tangent space is defined by them).
  MeshShading(const Mesh& mesh, const std::string& what);

  /// The records are stored in single precision, a cache line each (a corner's 56 bytes padded
  /// to 64, a triangle's 24 to 32), so that a ray hit reads four lines rather than about nine.
  /// Float keeps a relative precision of 6e-8, about 0.01 µm on a head of 20 cm, the precision
  /// of the ray tracer's own vertices.
  struct alignas(64) Corner {
    Eigen::Vector3f position;
    Eigen::Vector2f uv;
    Eigen::Vector3f normal;  ///< unit (or zero, see corner_normals)
    Eigen::Vector3f dp_du;   ///< unit accumulated dP/du direction (or zero)
    Eigen::Vector3f dp_dv;   ///< unit accumulated dP/dv direction (or zero)
  };
  struct alignas(32) Triangle {
    std::array<int, 3> corners;   ///< indices into corners(), in the fan triangle's order
    Eigen::Vector3f face_normal;  ///< unit geometric normal (zero: no area)
  };

  /// A point of the surface with its UV and tangent frame.
  struct Point {
    Eigen::Vector3d position;
    Eigen::Vector2d uv;
    TangentFrame frame;
  };

  const std::vector<Triangle>& triangles() const { return triangles_; }
  const std::vector<Corner>& corners() const { return corners_; }
  /// Corner k (0, 1, 2) of triangle t.
  const Corner& corner(int t, int k) const {
    return corners_[std::size_t(triangles_[std::size_t(t)].corners[std::size_t(k)])];
  }

  /// Asks the processor to bring triangle `t`'s record toward the cache (a hint, no effect on
  /// results). A renderer that has found the hits of a row of rays calls it for each before
  /// evaluating any, so the misses overlap instead of stalling one at a time.
  void prefetch_triangle(int t) const { prefetch(&triangles_[std::size_t(t)]); }
  /// The same for the corners of triangle `t` (reads the triangle's record).
  void prefetch_corners(int t) const {
    for (int k = 0; k < 3; ++k) prefetch(&corner(t, k));
  }

  /// The point of triangle `t` with barycentric coordinates `b` (weights of corners 0, 1, 2,
  /// summing to 1): position and UV interpolated linearly, the frame from tangent_frame() on the
  /// interpolated normal (the face normal where the interpolation cancels) and derivatives.
  /// `t` must have area. The arithmetic is in double on the stored (float) records.
  Point evaluate(int t, const Eigen::Vector3d& b) const;

 private:
  // A record is one cache line (see Corner).
  template <class Record>
  static void prefetch(const Record* r) {
    prefetch_line(reinterpret_cast<const char*>(r));
  }
  // A volatile asm, not __builtin_prefetch: GCC 12 counts that builtin as free of side effects,
  // so a function that only prefetches is found const and its calls are deleted (the renderer's
  // prefetch pass vanished from the binary that way).
  static void prefetch_line(const char* p) { asm volatile("prefetcht0 %0" : : "m"(*p)); }

  std::vector<Triangle> triangles_;
  std::vector<Corner> corners_;
};

}  // namespace crease
