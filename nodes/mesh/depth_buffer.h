// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "nodes/capture/camera.h"
#include "nodes/mesh/mesh_shading.h"

namespace crease {

/// A mesh as a camera sees it: for every pixel centre of the camera's image, the nearest triangle
/// of a MeshShading (its index), from a z-buffer rasterisation (TriangleRaster; depth compared as
/// camera z, interpolated perspective-correctly as 1/z; equal depths keep the lower index, so the
/// buffer is the same for any thread count). Triangles reaching to or behind the camera's centre
/// plane (a vertex with camera z ≤ 0) are left out: meshes are expected in front of the camera.
class DepthBuffer {
 public:
  DepthBuffer(const MeshShading& shading, const Camera& camera);

  const Camera& camera() const { return camera_; }

  /// The triangle seen at the centre of pixel (x, y) of the camera image; −1 for none.
  int triangle(int x, int y) const {
    return triangles_[std::size_t(y) * std::size_t(camera_.width) + std::size_t(x)];
  }

  /// Where the ray through continuous pixel position `pixel` (x right, y down, see
  /// nodes/capture/camera.h) meets the plane of triangle t: camera z (world units; +inf when the
  /// ray runs along the plane) and the barycentric coordinates of the meeting point.
  /// Perspective-correct, unlike barycentrics interpolated on the image.
  struct RayHit {
    double depth;
    Eigen::Vector3d barycentric;
  };
  RayHit intersect(int t, const Eigen::Vector2d& pixel) const;

  /// Whether the camera sees `world`, a point on the mesh: it is in front of the camera, projects
  /// into the image, and none of the triangles seen at the (up to) four pixel centres around its
  /// projection p both holds p (the ray to the point meets it inside, to 1e-6 in barycentric
  /// terms) and meets that ray nearer than the point by more than `tolerance` × its depth.
  /// Only triangles that hold p count, so a neighbouring facet of the point's own surface, whose
  /// plane extended to p can pass well in front of it on a coarse mesh at a grazing view, never
  /// occludes it. Within a pixel of an occluder's outline the answer follows the pixel centres.
  bool sees(const Eigen::Vector3d& world, double tolerance) const;

 private:
  Camera camera_;
  Eigen::Matrix3d inverse_K_;
  std::vector<std::array<Eigen::Vector3d, 3>> vertices_;  ///< per triangle, in the camera frame
  std::vector<int> triangles_;                            ///< per pixel, row-major
};

}  // namespace crease
