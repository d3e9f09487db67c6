// SPDX-License-Identifier: Apache-2.0
#include "renderer/materials.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "nodes/detail/apply_detail.h"
#include "renderer/sampling.h"
#include "renderer/texture.h"

namespace crease::renderer {
namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;

Eigen::Vector3f reflect(const Eigen::Vector3f& w, const Eigen::Vector3f& m) {
  return 2 * w.dot(m) * m - w;
}

}  // namespace

Eigen::Vector3f valid_reflection_normal(const Eigen::Vector3f& n, const Eigen::Vector3f& ng,
                                        const Eigen::Vector3f& wo) {
  const float cos_g = wo.dot(ng);
  const float margin = std::min(0.01f, 0.9f * cos_g);
  const auto above = [&](const Eigen::Vector3f& m) { return reflect(wo, m).dot(ng) >= margin; };
  if (!(cos_g > 0) || above(n)) return n;
  // ng itself passes (its mirror direction is at cos_g ≥ margin above the surface): bisect the
  // arc from n to ng for the normal nearest n that passes, 24 halvings (to 2^−24 of the arc).
  const auto along = [&](float t) { return ((1 - t) * n + t * ng).normalized(); };
  float lo = 0, hi = 1;
  for (int i = 0; i < 24; ++i) {
    const float mid = 0.5f * (lo + hi);
    (above(along(mid)) ? hi : lo) = mid;
  }
  return along(hi);
}

Eigen::Vector3f shading_normal(const Material& material, const MeshShading::Point& point) {
  if (!material.normal_map && !material.detail.map) return point.frame.normal.cast<float>();
  Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
  if (material.normal_map) {
    const Eigen::Vector3f mapped = sample_texture(material.normal_map, point.uv).rgb.cast<float>();
    if (mapped.norm() > 0) n = mapped.normalized();
  }
  if (material.detail.map) {
    const BilinearSample d = sample_texture(material.detail.map, point.uv);
    const float w = material.detail.strength * float(std::clamp(d.weight, 0.0, 1.0));
    const Eigen::Vector3f detailed =
        detail_normal(n, n, d.rgb.cast<float>(), w, material.detail.mode);
    if (detailed.squaredNorm() > 0) n = detailed;
  }
  const Eigen::Vector3f world = point.frame.to_world(n.cast<double>()).cast<float>();
  return world.norm() > 0 ? world.normalized() : point.frame.normal.cast<float>();
}

Bsdf::Bsdf(const Material& material, const MeshShading::Point& point, const Eigen::Vector3f& wo,
           const Eigen::Vector3f& ng, bool subsurface) {
  const Eigen::Vector3f n_frame = point.frame.normal.cast<float>();
  Eigen::Vector3f n = shading_normal(material, point);
  // The back side: the surface's own normal points away from the facet side the viewer is on
  // (ng faces wo). Judged by ng, not by wo, since at a silhouette the interpolated normal faces
  // away from the viewer on the front side too.
  if (n_frame.dot(ng) < 0) n = -n;
  n = valid_reflection_normal(n, ng, wo);
  // Keep the tangent toward +u so that anisotropic extensions see the UV layout (the isotropic
  // lobes do not depend on it): the frame's own where n is its normal (without maps), which is
  // perpendicular to it already, else made so by Gram-Schmidt.
  Eigen::Vector3f t = point.frame.tangent.cast<float>();
  if (n == n_frame) {
    frame_.t = t;
    frame_.b = n.cross(t);
  } else if (t -= n * n.dot(t); t.norm() > 1e-6f) {
    frame_.t = t.normalized();
    frame_.b = n.cross(frame_.t);
  } else {
    orthonormal_basis(n, frame_.t, frame_.b);
  }
  frame_.n = n;
  wo_ = frame_.to_local(wo);

  albedo_ = material.albedo;
  if (material.albedo_map)
    albedo_ *= sample_texture(material.albedo_map, point.uv).rgb.cast<float>().array();
  if (material.type == MaterialType::Lambert) return;

  lobes_ = 2;
  float roughness = material.roughness, specular = material.specular;
  if (material.roughness_map)
    roughness *= float(sample_texture(material.roughness_map, point.uv).rgb.x());
  if (material.specular_map)
    specular *= float(sample_texture(material.specular_map, point.uv).rgb.x());
  for (int k = 0; k < 2; ++k) {
    ggx_[k].alpha = std::clamp(SkinParameters::kAlpha[k] * roughness, 1e-3f, 1.0f);
    lambda_o_[k] = ggx_[k].lambda(wo_);
  }
  f0_ = std::clamp(SkinParameters::kF0 * specular, 0.0f, 1.0f);
  diffuse_o_ = 1 - fresnel(wo_.z());
  subsurface_ = subsurface && (material.mean_free_path > 0).all();
  // Pick the specular lobes about as often as they reflect: F rises from F0 to 1 at grazing.
  p_specular_ = f0_ > 0 ? std::clamp(4 * fresnel(wo_.z()), 0.1f, 0.9f) : 0.0f;
}

Bsdf Bsdf::subsurface_exit(const Eigen::Vector3f& n, const Eigen::Vector3f& wo) {
  Bsdf bsdf;
  bsdf.frame_.n = n.dot(wo) >= 0 ? n : Eigen::Vector3f(-n);
  orthonormal_basis(bsdf.frame_.n, bsdf.frame_.t, bsdf.frame_.b);
  bsdf.wo_ = bsdf.frame_.to_local(wo);
  return bsdf;
}

Bsdf::Value Bsdf::eval(const Eigen::Vector3f& wi_world) const {
  const Eigen::Vector3f& wo = wo_;
  const Eigen::Vector3f wi = frame_.to_local(wi_world);
  Value v;
  if (wo.z() <= 0 || wi.z() <= 0) return v;
  const float p_diffuse = 1 - p_specular_;
  if (lobes_ == 0) {
    v.diffuse = albedo_ * kInvPi;
    v.pdf = wi.z() * kInvPi;
    return v;
  }
  if (!subsurface_) {
    v.diffuse = albedo_ * (kInvPi * (1 - fresnel(wi.z())) * diffuse_o_);
    v.pdf = p_diffuse * wi.z() * kInvPi;
  }
  const Eigen::Vector3f m = (wo + wi).normalized();
  const float f = fresnel(wo.dot(m));
  float specular = 0;
  for (int k = 0; k < lobes_; ++k) {
    const Ggx::Reflection r = ggx_[k].reflection(wo, lambda_o_[k], wi, m);
    specular += SkinParameters::kWeight[k] * r.brdf;
    v.pdf += p_specular_ * SkinParameters::kWeight[k] * r.pdf;
  }
  v.specular = Rgb::Constant(f * specular);
  return v;
}

std::optional<Bsdf::Sample> Bsdf::sample(float u_lobe, const Eigen::Vector2f& u) const {
  const Eigen::Vector3f& wo = wo_;
  if (wo.z() <= 0) return std::nullopt;
  Sample s;
  if (u_lobe >= p_specular_) {
    const Eigen::Vector3f local = cosine_hemisphere(u);
    if (subsurface_) {
      // Diffuse transmission into the surface: cos θ / π sampled exactly, so f cos / pdf is the
      // transmitted share 1 − F(cos θ_o) over the probability of this choice.
      s.wi = frame_.to_world(Eigen::Vector3f(local.x(), local.y(), -local.z()));
      s.subsurface = true;
      s.entry_weight = diffuse_o_ / (1 - p_specular_);
      return s;
    }
    s.wi = frame_.to_world(local);
  } else {
    const int k = u_lobe < p_specular_ * SkinParameters::kWeight[0] ? 0 : 1;
    const Eigen::Vector3f m = ggx_[k].sample_visible_normal(wo, u);
    const Eigen::Vector3f wi = reflect(wo, m);
    if (wi.z() <= 0) return std::nullopt;
    s.wi = frame_.to_world(wi);
  }
  s.value = eval(s.wi);
  if (!(s.value.pdf > 0)) return std::nullopt;
  return s;
}

}  // namespace crease::renderer
