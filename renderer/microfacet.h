// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace crease::renderer {

/// The GGX (Trowbridge-Reitz) microfacet distribution, isotropic with width α, in a local frame
/// whose +z is the (shading) normal. Directions are unit and point away from the surface.
///
/// D(m) = α² / (π (cos²θ_m (α² − 1) + 1)²) (Walter, Marschner, Li & Torrance, "Microfacet models
/// for refraction through rough surfaces", EGSR 2007, eq. 33); Smith's Λ(ω) =
/// (√(1 + α² tan²θ) − 1) / 2, with the height-correlated masking-shadowing
/// G₂ = 1 / (1 + Λ(ωo) + Λ(ωi)) (Heitz, "Understanding the masking-shadowing function", JCGT 2014);
/// sampling of the visible normals D_ωo(m) = G₁(ωo) max(0, ωo·m) D(m) / cos θ_o (Heitz, "Sampling
/// the GGX distribution of visible normals", JCGT 2018).
struct Ggx {
  float alpha;

  float lambda(const Eigen::Vector3f& w) const;
  /// A visible normal for `wo` (cos θ_o > 0) from two uniform numbers.
  Eigen::Vector3f sample_visible_normal(const Eigen::Vector3f& wo, const Eigen::Vector2f& u) const;
  /// Reflection from ωo to ωi (both above the surface) about their half vector m (unit, the
  /// caller's normalize(ωo + ωi)): the BRDF without Fresnel, D G₂ / (4 cos θ_o cos θ_i), and the
  /// density of ωi when m is drawn by sample_visible_normal(), D_ωo(m) / (4 ωo·m). Together,
  /// since next-event estimation needs both and they share D(m) and Λ(ωo); `lambda_o` is
  /// lambda(ωo), which a shading point computes once for all its lights.
  struct Reflection {
    float brdf = 0, pdf = 0;
  };
  Reflection reflection(const Eigen::Vector3f& wo, float lambda_o, const Eigen::Vector3f& wi,
                        const Eigen::Vector3f& m) const;
};

/// Schlick's approximation of the Fresnel reflectance, F0 + (1 − F0)(1 − cos θ)⁵.
inline float schlick_fresnel(float f0, float cos_theta) {
  const float c = 1 - (cos_theta > 0 ? (cos_theta < 1 ? cos_theta : 1) : 0);
  const float c2 = c * c;
  return f0 + (1 - f0) * c2 * c2 * c;
}

}  // namespace crease::renderer
