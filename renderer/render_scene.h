// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "nodes/mesh/mesh_shading.h"
#include "renderer/embree_scene.h"
#include "renderer/lights.h"
#include "renderer/scene.h"

namespace crease::renderer {

/// The expensive, light-independent part of a scene: each mesh subdivided
/// (renderer/subdivision.h) into its smooth shading fields (nodes/mesh/mesh_shading.h, whose
/// evaluate() gives a hit its position, UV and tangent frame through nodes' tangent_frame(), the
/// frame the bake used) and the Embree BVH of those triangles. A host that relights (the Relight
/// node, a light sweep) builds it once and pairs it with new lights, camera and materials.
///
/// A mesh without UVs gets one UV, (0, 0), at every corner: its tangent frames then come from the
/// normal alone (tangent_frame()'s fallback), which is all a material without maps needs.
class SceneGeometry {
 public:
  /// Throws BadInput naming the mesh for one that cannot be subdivided or shaded.
  explicit SceneGeometry(const std::vector<SceneMesh>& meshes);

  const EmbreeScene& embree() const { return *embree_; }
  int mesh_count() const { return int(meshes_.size()); }
  const MeshShading& mesh(int i) const { return meshes_[std::size_t(i)]; }
  int material_of(int mesh) const { return mesh_materials_[std::size_t(mesh)]; }
  const std::string& name(int mesh) const { return names_[std::size_t(mesh)]; }
  bool has_uvs(int mesh) const { return mesh_uvs_[std::size_t(mesh)]; }
  /// Rays leave surfaces this far along the geometric normal (1e-5 of the scene's diagonal, so
  /// float rounding of positions never lets a surface shadow itself).
  float ray_epsilon() const { return ray_epsilon_; }
  std::size_t triangle_count() const;

 private:
  std::vector<MeshShading> meshes_;
  std::vector<int> mesh_materials_;
  std::vector<std::string> names_;
  std::vector<bool> mesh_uvs_;
  std::unique_ptr<EmbreeScene> embree_;
  float ray_epsilon_ = 0;
};

/// A Scene made ready to render, shared by every tile and thread: its geometry, the camera,
/// the materials and the lights with their sampling distributions.
class RenderScene {
 public:
  /// Builds the geometry too. Throws BadInput as SceneGeometry does, and for a mesh without UVs
  /// whose material has maps.
  explicit RenderScene(const Scene& scene);
  /// With geometry built before (from meshes whose material indices refer to
  /// scene.materials); scene.meshes is not looked at.
  RenderScene(const Scene& scene, std::shared_ptr<const SceneGeometry> geometry);

  const Camera& camera() const { return camera_; }
  const std::vector<Material>& materials() const { return materials_; }
  const SceneLights& lights() const { return lights_; }
  const SceneGeometry& geometry() const { return *geometry_; }
  const std::shared_ptr<const SceneGeometry>& shared_geometry() const { return geometry_; }
  int samples() const { return samples_; }
  int max_depth() const { return max_depth_; }
  Sampler sampler() const { return sampler_; }
  const Adaptive& adaptive() const { return adaptive_; }

 private:
  Camera camera_;
  std::vector<Material> materials_;
  SceneLights lights_;
  std::shared_ptr<const SceneGeometry> geometry_;
  int samples_ = 1, max_depth_ = 1;
  Sampler sampler_ = Sampler::sobol;
  Adaptive adaptive_;
};

}  // namespace crease::renderer
