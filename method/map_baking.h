// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <string>

#include "nodes/capture/camera.h"
#include "nodes/image/image.h"
#include "nodes/mesh/bake.h"
#include "nodes/mesh/mesh.h"

namespace crease {

/// Vector maps moved between a camera's image and a mesh's UV layout, as `crease bake` moves them
/// (nodes/mesh/bake.h: maps are RGBA, RGB a vector, A validity; camera maps in image-vector
/// convention, x right, y up, z toward the camera; UV maps in tangent space, x = +u, y = +v,
/// z = the normal). `step` is told each stage's description (the depth buffer, the bake, the
/// padding) and may be empty. `mesh_name` names the mesh in messages (its file).
struct MapBake {
  std::function<void(const std::string&)> step;
  BakeOptions options;
};

/// Throws BadInput naming `mesh_name` for a mesh without texture coordinates.
void require_uv_layout(const Mesh& mesh, const std::string& mesh_name);

/// The camera map `map` (its bounds: the camera's image or inside it) baked into a `uv_size` ×
/// `uv_size` layout and padded by `padding` texels (pad_uv_islands: RGB extrapolated, A = 0).
/// Throws BadInput for a mesh BakeScene refuses, a camera validate_camera refuses, a padding
/// outside 0 to kMaxUvPadding.
Image bake_camera_map(const ConstImageView& map, const Mesh& mesh, const Camera& camera,
                      const std::string& mesh_name, int uv_size, int padding, const MapBake& bake);

/// The square UV map `uv_map` (bounds (0, 0) to (M, M)) moved back into the camera's image.
Image bake_uv_map(const ConstImageView& uv_map, const Mesh& mesh, const Camera& camera,
                  const std::string& mesh_name, const MapBake& bake);

}  // namespace crease
