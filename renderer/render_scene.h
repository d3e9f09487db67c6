// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <vector>

#include "nodes/mesh_shading.h"
#include "renderer/embree_scene.h"
#include "renderer/lights.h"
#include "renderer/scene.h"

namespace crease::render {

/// A Scene made ready to render, once per scene and shared by every tile and thread: each mesh
/// subdivided (renderer/subdivision.h) into its smooth shading fields (nodes/mesh_shading.h,
/// whose evaluate() gives a hit its position, UV and tangent frame through nodes'
/// tangent_frame(), the frame the bake used), the Embree BVH of those triangles, the lights with
/// their sampling distributions.
///
/// A mesh without UVs gets one UV, (0, 0), at every corner: its tangent frames then come from the
/// normal alone (tangent_frame()'s fallback), which is all a material without maps needs.
class RenderScene {
 public:
  /// Throws BadInput naming the mesh for a mesh that cannot be subdivided or shaded, and for one
  /// without UVs whose material has maps.
  explicit RenderScene(const Scene& scene);

  const Camera& camera() const { return camera_; }
  const std::vector<Material>& materials() const { return materials_; }
  const SceneLights& lights() const { return lights_; }
  const EmbreeScene& embree() const { return *embree_; }
  const MeshShading& mesh(int i) const { return meshes_[std::size_t(i)]; }
  int material_of(int mesh) const { return mesh_materials_[std::size_t(mesh)]; }
  int samples() const { return samples_; }
  int max_depth() const { return max_depth_; }
  /// Rays leave surfaces this far along the geometric normal (1e-5 of the scene's diagonal, so
  /// float rounding of positions never lets a surface shadow itself).
  float ray_epsilon() const { return ray_epsilon_; }
  std::size_t triangle_count() const;

 private:
  Camera camera_;
  std::vector<Material> materials_;
  SceneLights lights_;
  std::vector<MeshShading> meshes_;
  std::vector<int> mesh_materials_;
  std::unique_ptr<EmbreeScene> embree_;
  int samples_ = 1, max_depth_ = 1;
  float ray_epsilon_ = 0;
};

}  // namespace crease::render
