// SPDX-License-Identifier: Apache-2.0
#include "method/map_baking.h"

#include <algorithm>
#include <cstdint>

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/image/channel_arithmetic.h"
#include "nodes/mesh/uv_padding.h"

namespace crease {
namespace {

/// The share of `image`'s pixels with A > 0, for the progress line.
double seen_fraction(const Image& image) {
  const std::int64_t seen = count_above(image, image.bounds(), 0.0f, {3});
  return double(seen) / double(std::max<std::int64_t>(1, image.bounds().area()));
}

void report(const MapBake& bake, const std::string& what) {
  if (bake.step) bake.step(what);
}

}  // namespace

void require_uv_layout(const Mesh& mesh, const std::string& mesh_name) {
  if (!mesh.has_uvs())
    throw_bad_input(fmt::format(
        "{}: the mesh has no texture coordinates (vt); baking needs a UV layout", mesh_name));
}

Image bake_camera_map(const ConstImageView& map, const Mesh& mesh, const Camera& camera,
                      const std::string& mesh_name, int uv_size, int padding, const MapBake& bake) {
  const BakeScene scene(mesh, camera, uv_size, mesh_name);
  report(bake, "depth buffer");
  const Rect layout = Rect::from_size(uv_size, uv_size);
  Image baked(layout, 4);
  bake_to_uv(baked, map, scene, layout, bake.options);
  report(bake, fmt::format("baked to {}x{} texels, {:.1f}% seen", uv_size, uv_size,
                           100 * seen_fraction(baked)));
  Image padded(layout, 4);
  pad_uv_islands(padded, baked, layout, {padding});
  report(bake, fmt::format("padded by {} texel{}", padding, padding == 1 ? "" : "s"));
  return padded;
}

Image bake_uv_map(const ConstImageView& uv_map, const Mesh& mesh, const Camera& camera,
                  const std::string& mesh_name, const MapBake& bake) {
  const BakeScene scene(mesh, camera, uv_map.bounds().width(), mesh_name);
  report(bake, "depth buffer");
  const Rect image = Rect::from_size(camera.width, camera.height);
  Image result(image, 4);
  bake_to_camera(result, uv_map, scene, image, bake.options);
  report(bake,
         fmt::format("UV map to the camera, {:.1f}% of pixels seen", 100 * seen_fraction(result)));
  return result;
}

}  // namespace crease
