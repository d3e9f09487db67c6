// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/depth_buffer.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "nodes/mesh/triangle_raster.h"

namespace crease {

DepthBuffer::DepthBuffer(const MeshShading& shading, const Camera& camera)
    : camera_(camera),
      inverse_K_(camera.K.inverse()),
      vertices_(shading.triangles().size()),
      triangles_(std::size_t(camera.width) * std::size_t(camera.height), -1) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::array<Eigen::Vector2d, 3>> screen(vertices_.size());
  std::vector<Eigen::Vector3d> inverse_depth(vertices_.size());
  for (std::size_t t = 0; t < vertices_.size(); ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      const Eigen::Vector3d c =
          camera.to_camera(shading.corner(int(t), int(k)).position.cast<double>());
      vertices_[t][k] = c;
      inverse_depth[t][Eigen::Index(k)] = 1.0 / c.z();
      // A vertex at or behind the centre plane has no image: the raster skips the triangle.
      screen[t][k] =
          c.z() > 0 ? Eigen::Vector2d((camera.K * c).hnormalized()) : Eigen::Vector2d(nan, nan);
    }
  const TriangleRaster raster(screen, Rect::from_size(camera.width, camera.height));
  raster.for_each_band(raster.grid(), [&](const Rect& rows) {
    std::vector<double> nearest(std::size_t(rows.area()), std::numeric_limits<double>::infinity());
    raster.rasterize(rows, [&](int t, int x, int y, const Eigen::Vector3d& b) {
      const double depth = 1.0 / b.dot(inverse_depth[std::size_t(t)]);
      const std::size_t band =
          std::size_t(y - rows.y0) * std::size_t(rows.width()) + std::size_t(x - rows.x0);
      if (depth < nearest[band]) {
        nearest[band] = depth;
        triangles_[std::size_t(y) * std::size_t(camera.width) + std::size_t(x)] = t;
      }
    });
  });
}

DepthBuffer::RayHit DepthBuffer::intersect(int t, const Eigen::Vector2d& pixel) const {
  const std::array<Eigen::Vector3d, 3>& c = vertices_[std::size_t(t)];
  // K has K(2,2) = 1 and a zero last row otherwise, so the ray's direction has z = 1 and the
  // ray parameter is the depth.
  const Eigen::Vector3d d = inverse_K_ * pixel.homogeneous();
  const Eigen::Vector3d e1 = c[1] - c[0], e2 = c[2] - c[0], n = e1.cross(e2);
  const double along = n.dot(d);
  if (along == 0)
    return {std::numeric_limits<double>::infinity(), Eigen::Vector3d::Constant(1.0 / 3.0)};
  const double depth = n.dot(c[0]) / along;
  const Eigen::Vector3d q = depth * d - c[0];
  const double n2 = n.squaredNorm();
  const double b1 = q.cross(e2).dot(n) / n2, b2 = e1.cross(q).dot(n) / n2;
  return {depth, Eigen::Vector3d(1.0 - b1 - b2, b1, b2)};
}

bool DepthBuffer::sees(const Eigen::Vector3d& world, double tolerance) const {
  const Eigen::Vector3d c = camera_.to_camera(world);
  if (!(c.z() > 0)) return false;
  const Eigen::Vector2d p = (camera_.K * c).hnormalized();
  if (!(p.x() >= 0 && p.y() >= 0 && p.x() < camera_.width && p.y() < camera_.height)) return false;
  const int x0 = int(std::floor(p.x() - 0.5)), y0 = int(std::floor(p.y() - 0.5));
  for (int y = y0; y <= y0 + 1; ++y)
    for (int x = x0; x <= x0 + 1; ++x) {
      if (x < 0 || y < 0 || x >= camera_.width || y >= camera_.height) continue;
      const int t = triangle(x, y);
      if (t < 0) continue;
      const RayHit hit = intersect(t, p);
      if (hit.barycentric.minCoeff() >= -1e-6 && hit.depth < c.z() * (1 - tolerance)) return false;
    }
  return true;
}

}  // namespace crease
