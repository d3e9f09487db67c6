// SPDX-License-Identifier: Apache-2.0
#include "renderer/primary_hits.h"

namespace crease::renderer {

namespace {

bool same_map(const TextureMap& a, const TextureMap& b) {
  return a.image == b.image;
}

bool same_material(const Material& a, const Material& b) {
  return a.type == b.type && (a.albedo == b.albedo).all() && a.roughness == b.roughness &&
         a.specular == b.specular && (a.mean_free_path == b.mean_free_path).all() &&
         same_map(a.albedo_map, b.albedo_map) && same_map(a.specular_map, b.specular_map) &&
         same_map(a.roughness_map, b.roughness_map) && same_map(a.normal_map, b.normal_map) &&
         same_map(a.detail.map, b.detail.map) && a.detail.strength == b.detail.strength &&
         a.detail.mode == b.detail.mode;
}

bool same_light(const Light& a, const Light& b) {
  return a.type == b.type && a.direction == b.direction && (a.irradiance == b.irradiance).all() &&
         a.centre == b.centre && a.radius == b.radius && a.edge_u == b.edge_u &&
         a.edge_v == b.edge_v && (a.radiance == b.radiance).all() && a.map == b.map &&
         a.orientation == b.orientation;
}

}  // namespace

bool PrimaryHits::same(const Key& key) const {
  if (!key_) return false;
  const std::shared_ptr<const SceneGeometry> a = key_->geometry.lock(), b = key.geometry.lock();
  const Camera &c = key_->camera, &d = key.camera;
  return a && a == b && c.width == d.width && c.height == d.height && c.K == d.K && c.R == d.R &&
         c.t == d.t && key_->frame == key.frame && key_->sampler == key.sampler &&
         key_->centred == key.centred && key_->region == key.region && key_->samples == key.samples;
}

bool PrimaryHits::prepare(const Key& key) {
  if (same(key)) return !hits_.empty();
  key_ = key;
  hits_.clear();
  hits_.shrink_to_fit();
  stored_.clear();
  const std::size_t rows = std::size_t(key.region.height()) * std::size_t(key.samples);
  const std::size_t count = rows * std::size_t(key.region.width());
  if (count == 0 || count > max_bytes_ / sizeof(std::optional<Hit>)) return false;
  hits_.resize(count);
  stored_.assign(rows, 0);
  lights_.clear();
  materials_.clear();
  records_.clear();
  shading_.clear();
  row_render_.clear();
  return true;
}

bool PrimaryHits::prepare_lights(const std::vector<Light>& lights,
                                 const std::vector<Material>& materials) {
  const std::size_t rows = std::size_t(key_->region.height());
  const std::size_t pixels = rows * std::size_t(key_->region.width());
  const std::size_t bytes =
      hits_.size() * sizeof(std::optional<Hit>) +
      pixels * (lights.size() * sizeof(LightRecord) + sizeof(std::optional<ShadingPoint>));
  if (bytes > max_bytes_) {
    lights_.clear();
    materials_.clear();
    records_ = {};
    shading_ = {};
    row_render_.clear();
    return false;
  }
  same_materials_ = materials.size() == materials_.size();
  for (std::size_t m = 0; same_materials_ && m < materials.size(); ++m)
    same_materials_ = same_material(materials[m], materials_[m]);
  const bool same = same_materials_ && lights.size() == lights_.size();
  unchanged_.assign(lights.size(), 0);
  for (std::size_t i = 0; same && i < lights.size(); ++i)
    unchanged_[i] = same_light(lights[i], lights_[i]);
  lights_ = lights;
  materials_ = materials;
  records_.resize(pixels * lights.size());
  shading_.resize(pixels);
  row_render_.resize(rows, -1);
  ++render_;
  return true;
}

bool PrimaryHits::reusable(int y, int i) const {
  return unchanged_[std::size_t(i)] && row_render_[std::size_t(y - key_->region.y0)] == render_ - 1;
}

PrimaryHits::LightRecord* PrimaryHits::light_row(int y) {
  return records_.data() +
         std::size_t(y - key_->region.y0) * std::size_t(key_->region.width()) * lights_.size();
}

std::optional<ShadingPoint>* PrimaryHits::shading_row(int y) {
  return shading_.data() + std::size_t(y - key_->region.y0) * std::size_t(key_->region.width());
}

bool PrimaryHits::shading_reusable(int y) const {
  return same_materials_ && row_render_[std::size_t(y - key_->region.y0)] == render_ - 1;
}

void PrimaryHits::lights_recorded(int y) {
  row_render_[std::size_t(y - key_->region.y0)] = render_;
}

const std::optional<Hit>* PrimaryHits::row(int s, int y) const {
  const std::size_t r =
      std::size_t(s) * std::size_t(key_->region.height()) + std::size_t(y - key_->region.y0);
  return stored_[r] ? hits_.data() + r * std::size_t(key_->region.width()) : nullptr;
}

std::optional<Hit>* PrimaryHits::fill(int s, int y) {
  const std::size_t r =
      std::size_t(s) * std::size_t(key_->region.height()) + std::size_t(y - key_->region.y0);
  return hits_.data() + r * std::size_t(key_->region.width());
}

void PrimaryHits::stored(int s, int y) {
  stored_[std::size_t(s) * std::size_t(key_->region.height()) + std::size_t(y - key_->region.y0)] =
      1;
}

}  // namespace crease::renderer
