// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "renderer/embree_scene.h"
#include "renderer/rgb.h"
#include "renderer/sampling.h"
#include "renderer/scene.h"

namespace crease::renderer {

/// A direction toward a light, drawn for next-event estimation from a shading point.
struct LightSample {
  Eigen::Vector3f wi;  ///< unit, toward the light
  float distance = 0;  ///< to the light's surface along wi; infinity for lights at infinity
  Rgb radiance;        ///< arriving along wi; a delta light's irradiance instead
  float pdf = 0;       ///< per sr (0: no sample); 1 for delta lights
  bool delta = false;  ///< directional: no other strategy can find it (MIS weight 1)
};

/// Light reached by a ray (a BSDF sample or a camera ray): what it emits toward the ray's
/// origin and the density with which sample() would have chosen that direction.
struct LightHit {
  int light = -1;
  float t = 0;
  Rgb radiance;
  float pdf = 0;  ///< of sample(light, origin, ...) giving this direction, per sr
};

/// The scene's lights, ready to sample (the integrator samples each of them at every vertex):
/// - directional: its direction (a delta distribution);
/// - sphere: uniformly within the cone it subtends (pdf 1 / (2π(1 − cos θ_max)), exact for any
///   point outside it; a point inside sees no light);
/// - rect: uniformly over its area, pdf d² / (A cos θ_light) per sr; one-sided, emitting toward
///   edge_u × edge_v;
/// - environment: a constant colour uniformly over the sphere (pdf 1/4π); a map in proportion to
///   its luminance × sin θ texel by texel (a 2D piecewise-constant distribution, pdf per sr =
///   pdf(x, y) / (2π² sin θ)) and looked up per texel (nearest), so the density matches the
///   radiance it stands for.
///
/// The lat-long axes: world +y is up (the map's top row), and the direction of map position
/// (x, y) ∈ [0, 1)², x right and y down, is (sin θ sin φ, cos θ, sin θ cos φ) with θ = π y and
/// φ = 2π (x − 1/2): the map's centre looks toward +z, its quarter width toward −x. These are
/// the map's own axes; Light::orientation turns them into the world's.
///
/// Lights are not geometry: they cast no shadows on each other and the meshes' BVH does not
/// hold them; sphere and rect lights are intersected here, analytically.
class SceneLights {
 public:
  explicit SceneLights(const std::vector<Light>& lights);

  int count() const { return int(lights_.size()); }
  const std::vector<Light>& all() const { return lights_; }

  /// A direction toward light `i` from point `p` (two uniform numbers `u`).
  LightSample sample(int i, const Eigen::Vector3f& p, const Eigen::Vector2f& u) const;

  /// True when shadow rays toward light `i` from neighbouring points point alike (every light
  /// but the environment, whose samples go every way): worth tracing as packets.
  bool coherent_shadows(int i) const {
    return lights_[std::size_t(i)].type != LightType::Environment;
  }

  /// The closest sphere or rect light on `ray` before ray.t_max, if any.
  std::optional<LightHit> hit_area_light(const Ray& ray) const {
    if (area_lights_.empty()) return std::nullopt;  // inline: the common case costs nothing
    return closest_area_light(ray);
  }
  /// The environment seen along unit `direction` (index -1: there is none).
  std::optional<LightHit> environment(const Eigen::Vector3f& direction) const;
  /// False when no ray can reach emission (only directional lights, or black ones): a path's
  /// last ray, which could only find emission, is then not worth casting.
  bool emission_on_rays() const { return emission_on_rays_; }

 private:
  std::optional<LightHit> closest_area_light(const Ray& ray) const;
  Rgb environment_radiance(const Eigen::Vector3f& direction) const;
  float environment_pdf(const Eigen::Vector3f& direction) const;
  std::optional<LightHit> hit_sphere(int i, const Ray& ray) const;
  std::optional<LightHit> hit_rect(int i, const Ray& ray) const;

  std::vector<Light> lights_;
  std::vector<int> area_lights_;  ///< the sphere and rect lights, which rays can hit
  int environment_ = -1;
  bool emission_on_rays_ = false;
  std::optional<Distribution2D> environment_distribution_;
};

}  // namespace crease::renderer
