// SPDX-License-Identifier: Apache-2.0
#include "renderer/render_scene.h"

#include <fmt/format.h>

#include "nodes/error.h"
#include "renderer/subdivision.h"

namespace crease::render {

RenderScene::RenderScene(const Scene& scene)
    : camera_(scene.camera),
      materials_(scene.materials),
      lights_(scene.lights),
      samples_(scene.samples),
      max_depth_(scene.max_depth) {
  validate_camera(camera_, "scene camera");
  meshes_.reserve(scene.meshes.size());
  for (const SceneMesh& m : scene.meshes) {
    if (m.material < 0 || m.material >= int(materials_.size()))
      throw_bad_input(fmt::format("{}: material {} does not exist", m.name, m.material));
    const Material& material = materials_[std::size_t(m.material)];
    if (material.needs_uvs() && !m.mesh.has_uvs())
      throw_bad_input(fmt::format(
          "{}: the mesh has no texture coordinates (vt), which material \"{}\"'s maps need", m.name,
          material.name));
    Mesh refined = subdivide(m.mesh, m.subdivision, m.name);
    if (!refined.has_uvs()) {
      refined.uvs = {Eigen::Vector2d::Zero()};
      refined.uv_indices.assign(refined.position_indices.size(), 0);
    }
    meshes_.emplace_back(refined, m.name);
    mesh_materials_.push_back(m.material);
  }
  std::vector<const MeshShading*> shading;
  for (const MeshShading& m : meshes_) shading.push_back(&m);
  embree_ = std::make_unique<EmbreeScene>(shading);
  const Eigen::AlignedBox3f& b = embree_->bounds();
  ray_epsilon_ = b.isEmpty() ? 1e-5f : 1e-5f * std::max(1e-3f, b.diagonal().norm());
}

std::size_t RenderScene::triangle_count() const {
  std::size_t n = 0;
  for (const MeshShading& m : meshes_) n += m.triangles().size();
  return n;
}

}  // namespace crease::render
