// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>

#include <Eigen/Core>

#include "nodes/mesh/mesh_shading.h"
#include "renderer/microfacet.h"
#include "renderer/rgb.h"
#include "renderer/scene.h"

namespace crease::renderer {

/// Skin's fixed parameters (Material's roughness and specular scale them):
/// - specular reflectance at normal incidence F0 = 0.028, that of a dielectric of index 1.4
///   (((n − 1)/(n + 1))², the index of the skin's oily stratum corneum), with Schlick's Fresnel;
/// - two GGX lobes, α = 0.3 (weight 0.85: the sharp sheen of the oil layer) and α = 0.6
///   (weight 0.15: the broader reflection of the rougher, drier skin underneath), the two-lobe
///   shape that fits measured skin better than one lobe (Crease's choice of numbers);
/// - a diffuse base of the albedo, scaled by (1 − F(cos θ_i))(1 − F(cos θ_o)): light the
///   specular layer reflects does not reach it, and the product keeps the BRDF reciprocal.
///   With subsurface scattering on, that base is the random walk of renderer/subsurface.h.
struct SkinParameters {
  static constexpr float kF0 = 0.028f;
  static constexpr float kAlpha[2] = {0.3f, 0.6f};
  static constexpr float kWeight[2] = {0.85f, 0.15f};
};

/// An orthonormal shading frame: t, b, n (n the shading normal, out of the surface).
struct ShadingFrame {
  Eigen::Vector3f t, b, n;
  Eigen::Vector3f to_local(const Eigen::Vector3f& w) const {
    return {t.dot(w), b.dot(w), n.dot(w)};
  }
  Eigen::Vector3f to_world(const Eigen::Vector3f& l) const {
    return l.x() * t + l.y() * b + l.z() * n;
  }
};

/// The shading normal of `material` at `point`: the tangent-space normal map's vector (else
/// +z), with the detail map put on by nodes' detail_normal() (neutral = that base, weight
/// strength × the map's validity), taken to world space through the point's tangent frame
/// (nodes/mesh/tangent_frame.h: x = T toward +u, y = B toward +v, z = N). Unit.
Eigen::Vector3f shading_normal(const Material& material, const MeshShading::Point& point);

/// The shading normal's policy at grazing angles. Where a shading normal n (interpolated, or
/// bent by a normal or detail map) differs from the facet's geometric normal ng, the mirror
/// direction of the view about n can fall below the facet, and at a silhouette n can face away
/// from the viewer altogether: a BSDF about n would then reflect nothing back (a dark rim) or
/// send paths into the surface. So n is bent toward ng, in the plane of the two, just far enough
/// that the mirror direction of unit `wo` is at least min(0.01, 0.9 · wo·ng) above the facet
/// (cosine with ng), the approach production renderers take (Cycles' "ensure valid reflection";
/// Keller et al., "The Iray light transport simulation and rendering system", 2017, §A.3).
/// Returns n itself wherever it already passes, and where wo is not above ng. The bent normal is
/// an ordinary unit normal of an energy-conserving BSDF: it changes where light goes, never how
/// much (the white furnace holds). Unit `n` and `ng`.
Eigen::Vector3f valid_reflection_normal(const Eigen::Vector3f& n, const Eigen::Vector3f& ng,
                                        const Eigen::Vector3f& wo);

/// The BSDF at one shading point seen from one outgoing direction ωo: f(ωo, ωi) as a diffuse
/// and a specular part (the diffuse and specular AOVs), the density of the mixture that sample()
/// draws from, in world directions pointing away from the surface. It holds ωo and what depends
/// on it alone (Smith's Λ(ωo) per lobe, the Fresnel factor of the diffuse base), which every
/// light's eval() at the point shares.
class Bsdf {
 public:
  /// `subsurface`: skin's diffuse base goes under the surface (sample() returns entries, eval()
  /// has no diffuse part); false for Lambert, in preview, and when the mean free path is 0.
  /// `ng`: the unit geometric normal on the side of unit `wo`; the shading normal is bent toward
  /// it where it must be (valid_reflection_normal()).
  Bsdf(const Material& material, const MeshShading::Point& point, const Eigen::Vector3f& wo,
       const Eigen::Vector3f& ng, bool subsurface);

  /// Where a subsurface walk leaves the surface: a white Lambertian (the diffuse transmission
  /// out; the walk carried the colour) about the exit's shading normal `n`, normal and detail
  /// maps applied (shading_normal(): the wrinkles shade the light that leaves through them as
  /// they shade Lambert's), turned to the side of `wo`, the outward geometric normal there.
  static Bsdf subsurface_exit(const Eigen::Vector3f& n, const Eigen::Vector3f& wo);

  struct Value {
    Rgb diffuse = Rgb::Zero(), specular = Rgb::Zero();  ///< f, per sr (no cosine)
    float pdf = 0;  ///< of sample() returning ωi as a reflection, per sr
  };
  Value eval(const Eigen::Vector3f& wi) const;

  struct Sample {
    Eigen::Vector3f wi;
    Value value;
    /// Subsurface entry: ωi points into the surface and `entry_weight` (f cos / pdf of the
    /// diffuse transmission, colourless: the walk colours it) multiplies the throughput.
    bool subsurface = false;
    float entry_weight = 0;
  };
  std::optional<Sample> sample(float u_lobe, const Eigen::Vector2f& u) const;

  const ShadingFrame& frame() const { return frame_; }
  const Rgb& albedo() const { return albedo_; }

 private:
  Bsdf() = default;
  float fresnel(float cos_theta) const { return schlick_fresnel(f0_, cos_theta); }

  ShadingFrame frame_;
  Eigen::Vector3f wo_ = Eigen::Vector3f::UnitZ();  ///< ωo in the frame (local coordinates)
  Rgb albedo_ = Rgb::Ones();
  bool subsurface_ = false;
  int lobes_ = 0;  ///< 0: Lambert; 2: skin
  Ggx ggx_[2] = {{1}, {1}};
  float lambda_o_[2] = {0, 0};  ///< Λ(ωo) of each lobe
  float f0_ = 0;
  float diffuse_o_ = 0;  ///< 1 − F(cos θo): the share of the diffuse base that leaves toward ωo
  float p_specular_ = 0;  ///< probability that sample() picks a specular lobe
};

/// A path vertex on a surface as shading sees it: its BSDF (which holds ωo), its position and
/// the unit geometric normal on the side the path arrived from. What a light's next-event
/// estimate there needs, and no more.
struct ShadingPoint {
  Bsdf bsdf;
  Eigen::Vector3f p, ng;
};

}  // namespace crease::renderer
