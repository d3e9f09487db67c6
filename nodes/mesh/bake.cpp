// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/bake.h"

#include <vector>

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/image/bilinear_sample.h"
#include "nodes/image/parallel.h"
#include "nodes/mesh/uv_layout.h"

namespace crease {
namespace {

const Camera& checked_camera(const Camera& camera) {
  validate_camera(camera, "bake: the camera");
  return camera;
}

int checked_size(int uv_size, const std::string& what) {
  if (uv_size < 1)
    throw_bad_input(fmt::format("{}: the UV layout needs at least 1 texel, got {}", what, uv_size));
  return uv_size;
}

std::vector<std::array<Eigen::Vector2d, 3>> texel_triangles(const MeshShading& shading,
                                                            int uv_size) {
  std::vector<std::array<Eigen::Vector2d, 3>> triangles;
  triangles.reserve(shading.triangles().size());
  for (int t = 0; t < int(shading.triangles().size()); ++t)
    triangles.push_back({uv_to_texel(shading.corner(t, 0).uv.cast<double>(), uv_size),
                         uv_to_texel(shading.corner(t, 1).uv.cast<double>(), uv_size),
                         uv_to_texel(shading.corner(t, 2).uv.cast<double>(), uv_size)});
  return triangles;
}

bool faces_camera(const MeshShading::Point& point, const Camera& camera,
                  const BakeOptions& options) {
  const Eigen::Vector3d view = (camera.centre() - point.position).normalized();
  return point.frame.normal.dot(view) > options.min_facing;
}

void write(float* p, const Eigen::Vector3d& rgb, double a) {
  p[0] = float(rgb.x());
  p[1] = float(rgb.y());
  p[2] = float(rgb.z());
  p[3] = float(a);
}

void require_rgba(const ConstImageView& view, const char* operation, const char* role) {
  if (view.channels() < 4)
    throw_processing(fmt::format("{}: the {} needs 4 channels (RGB = vector, A = validity), has {}",
                                 operation, role, view.channels()));
}

}  // namespace

BakeScene::BakeScene(const Mesh& mesh, const Camera& camera, int uv_size, const std::string& what)
    : shading_(mesh, what),
      depth_(shading_, checked_camera(camera)),
      uv_size_(checked_size(uv_size, what)),
      uv_raster_(texel_triangles(shading_, uv_size_), Rect::from_size(uv_size_, uv_size_)) {}

void bake_to_uv(const ImageView& dst, const ConstImageView& camera_map, const BakeScene& scene,
                const Rect& region, const BakeOptions& options) {
  const char* operation = "bake to UV";
  require_covers(dst, region, operation, "destination");
  require_rgba(dst, operation, "destination");
  require_rgba(camera_map, operation, "camera-space map");
  const TriangleRaster& raster = scene.uv_raster();
  if (!raster.grid().contains(region))
    throw_processing(fmt::format("{}: the region lies outside the {}x{} UV layout", operation,
                                 scene.uv_size(), scene.uv_size()));
  const Camera& camera = scene.camera();
  raster.for_each_band(region, [&](const Rect& rows) {
    // The first triangle holding each texel's centre, and where in it.
    std::vector<int> triangle(std::size_t(rows.area()), -1);
    std::vector<Eigen::Vector3d> barycentric(triangle.size());
    auto at = [&](int x, int y) {
      return std::size_t(y - rows.y0) * std::size_t(rows.width()) + std::size_t(x - rows.x0);
    };
    raster.rasterize(rows, [&](int t, int x, int y, const Eigen::Vector3d& b) {
      if (triangle[at(x, y)] >= 0) return;
      triangle[at(x, y)] = t;
      barycentric[at(x, y)] = b;
    });
    for (int y = rows.y0; y < rows.y1; ++y)
      for (int x = rows.x0; x < rows.x1; ++x) {
        float* out = dst.pixel(x, y);
        write(out, Eigen::Vector3d::Zero(), 0);
        const int t = triangle[at(x, y)];
        if (t < 0) continue;
        const MeshShading::Point point = scene.shading().evaluate(t, barycentric[at(x, y)]);
        if (!faces_camera(point, camera, options) ||
            !scene.depth().sees(point.position, options.depth_tolerance))
          continue;
        const BilinearSample s = sample_bilinear(camera_map, camera.project(point.position));
        if (!(s.weight > 0)) continue;
        write(out, point.frame.to_tangent(camera.world_from_image_vector(s.rgb)), s.weight);
      }
  });
}

void bake_to_camera(const ImageView& dst, const ConstImageView& uv_map, const BakeScene& scene,
                    const Rect& region, const BakeOptions& options) {
  const char* operation = "bake to camera";
  require_covers(dst, region, operation, "destination");
  require_rgba(dst, operation, "destination");
  require_rgba(uv_map, operation, "UV map");
  const Camera& camera = scene.camera();
  if (!Rect::from_size(camera.width, camera.height).contains(region))
    throw_processing(fmt::format("{}: the region lies outside the camera's {}x{} image", operation,
                                 camera.width, camera.height));
  const int size = uv_map.bounds().width();
  if (uv_map.bounds() != Rect::from_size(size, size))
    throw_processing(
        fmt::format("{}: the UV map must be square with its origin at (0, 0)", operation));
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        float* out = dst.pixel(x, y);
        write(out, Eigen::Vector3d::Zero(), 0);
        const int t = scene.depth().triangle(x, y);
        if (t < 0) continue;
        const DepthBuffer::RayHit hit = scene.depth().intersect(t, {x + 0.5, y + 0.5});
        const MeshShading::Point point = scene.shading().evaluate(t, hit.barycentric);
        if (!faces_camera(point, camera, options)) continue;
        const BilinearSample s = sample_bilinear(uv_map, uv_to_texel(point.uv, size));
        if (!(s.weight > 0)) continue;
        write(out, camera.image_vector_from_world(point.frame.to_world(s.rgb)), s.weight);
      }
  });
}

}  // namespace crease
