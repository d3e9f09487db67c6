// SPDX-License-Identifier: Apache-2.0
#include "renderer/render_scene.h"

#include <fmt/format.h>

#include "nodes/error.h"
#include "renderer/subdivision.h"

namespace crease::renderer {

SceneGeometry::SceneGeometry(const std::vector<SceneMesh>& meshes) {
  meshes_.reserve(meshes.size());
  for (const SceneMesh& m : meshes) {
    Mesh refined = subdivide(m.mesh, m.subdivision, m.name);
    mesh_uvs_.push_back(refined.has_uvs());
    if (!refined.has_uvs()) {
      refined.uvs = {Eigen::Vector2d::Zero()};
      refined.uv_indices.assign(refined.position_indices.size(), 0);
    }
    meshes_.emplace_back(refined, m.name);
    mesh_materials_.push_back(m.material);
    names_.push_back(m.name);
  }
  std::vector<const MeshShading*> shading;
  for (const MeshShading& m : meshes_) shading.push_back(&m);
  embree_ = std::make_unique<EmbreeScene>(shading);
  const Eigen::AlignedBox3f& b = embree_->bounds();
  ray_epsilon_ = b.isEmpty() ? 1e-5f : 1e-5f * std::max(1e-3f, b.diagonal().norm());
}

std::size_t SceneGeometry::triangle_count() const {
  std::size_t n = 0;
  for (const MeshShading& m : meshes_) n += m.triangles().size();
  return n;
}

RenderScene::RenderScene(const Scene& scene)
    : RenderScene(scene, std::make_shared<SceneGeometry>(scene.meshes)) {}

RenderScene::RenderScene(const Scene& scene, std::shared_ptr<const SceneGeometry> geometry)
    : camera_(scene.camera),
      materials_(scene.materials),
      lights_(scene.lights),
      geometry_(std::move(geometry)),
      samples_(scene.samples),
      max_depth_(scene.max_depth),
      sampler_(scene.sampler),
      adaptive_(scene.adaptive) {
  validate_camera(camera_, "scene camera");
  for (int i = 0; i < geometry_->mesh_count(); ++i) {
    const int m = geometry_->material_of(i);
    const std::string& name = geometry_->name(i);
    if (m < 0 || m >= int(materials_.size()))
      throw_bad_input(fmt::format("{}: material {} does not exist", name, m));
    const Material& material = materials_[std::size_t(m)];
    if (material.needs_uvs() && !geometry_->has_uvs(i))
      throw_bad_input(fmt::format(
          "{}: the mesh has no texture coordinates (vt), which material \"{}\"'s maps need", name,
          material.name));
  }
}

}  // namespace crease::renderer
