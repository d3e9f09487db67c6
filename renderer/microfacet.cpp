// SPDX-License-Identifier: Apache-2.0
#include "renderer/microfacet.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace crease::renderer {

float Ggx::lambda(const Eigen::Vector3f& w) const {
  const float c2 = w.z() * w.z(), s2 = std::max(0.0f, 1 - c2);
  if (c2 <= 0) return std::numeric_limits<float>::infinity();
  return 0.5f * (std::sqrt(1 + alpha * alpha * s2 / c2) - 1);
}

Eigen::Vector3f Ggx::sample_visible_normal(const Eigen::Vector3f& wo,
                                           const Eigen::Vector2f& u) const {
  // Stretch to the hemisphere configuration, sample the projected disk, unstretch (Heitz 2018).
  const Eigen::Vector3f vh = Eigen::Vector3f(alpha * wo.x(), alpha * wo.y(), wo.z()).normalized();
  const float length2 = vh.x() * vh.x() + vh.y() * vh.y();
  const Eigen::Vector3f t1 =
      length2 > 0 ? Eigen::Vector3f(Eigen::Vector3f(-vh.y(), vh.x(), 0) / std::sqrt(length2))
                  : Eigen::Vector3f(Eigen::Vector3f::UnitX());
  const Eigen::Vector3f t2 = vh.cross(t1);
  const float r = std::sqrt(u.x()), phi = 2 * std::numbers::pi_v<float> * u.y();
  const float p1 = r * std::cos(phi);
  const float s = 0.5f * (1 + vh.z());
  const float p2 = (1 - s) * std::sqrt(std::max(0.0f, 1 - p1 * p1)) + s * r * std::sin(phi);
  const Eigen::Vector3f nh =
      p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1 - p1 * p1 - p2 * p2)) * vh;
  return Eigen::Vector3f(alpha * nh.x(), alpha * nh.y(), std::max(1e-6f, nh.z())).normalized();
}

Ggx::Reflection Ggx::reflection(const Eigen::Vector3f& wo, float lambda_o,
                                const Eigen::Vector3f& wi, const Eigen::Vector3f& m) const {
  if (wo.z() <= 0 || wi.z() <= 0 || m.z() <= 0) return {};
  // D(m) = α² / (π t²) written into each quotient, so that the lobe costs three divisions (with
  // Λ(ωi)'s) instead of six: next-event estimation evaluates it for every light at every vertex.
  const float a2 = alpha * alpha, t = m.z() * m.z() * (a2 - 1) + 1;
  const float d_denominator = std::numbers::pi_v<float> * t * t;
  Reflection r;
  r.brdf = a2 / (d_denominator * (1 + lambda_o + lambda(wi)) * (4 * wo.z() * wi.z()));
  // D_ωo(m) / (4 ωo·m) = G₁(ωo) D(m) / (4 cos θ_o), the ωo·m cancelling.
  if (wo.dot(m) > 0) r.pdf = a2 / (d_denominator * (1 + lambda_o) * (4 * wo.z()));
  return r;
}

}  // namespace crease::renderer
