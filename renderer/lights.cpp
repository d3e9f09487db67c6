// SPDX-License-Identifier: Apache-2.0
#include "renderer/lights.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

namespace crease::renderer {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

Eigen::Vector3f lat_long_direction(const Eigen::Vector2f& xy) {
  const float theta = kPi * xy.y(), phi = 2 * kPi * (xy.x() - 0.5f);
  return {std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi)};
}

Eigen::Vector2f lat_long_position(const Eigen::Vector3f& d) {
  const float theta = std::acos(std::clamp(d.y(), -1.0f, 1.0f));
  const float phi = std::atan2(d.x(), d.z());
  return {phi / (2 * kPi) + 0.5f, theta / kPi};
}

const float* texel(const Image& map, const Eigen::Vector2f& xy) {
  const Rect& b = map.bounds();
  const int x = std::clamp(int(xy.x() * float(b.width())), 0, b.width() - 1);
  const int y = std::clamp(int(xy.y() * float(b.height())), 0, b.height() - 1);
  return map.pixel(b.x0 + x, b.y0 + y);
}

}  // namespace

SceneLights::SceneLights(const std::vector<Light>& lights) : lights_(lights) {
  for (int i = 0; i < count(); ++i) {
    const LightType type = lights_[std::size_t(i)].type;
    if (type == LightType::Environment) environment_ = i;
    if (type == LightType::Sphere || type == LightType::Rect) area_lights_.push_back(i);
    // A ray can find emission on every light but a directional one, unless it is black (an
    // environment map is taken to hold light: a black one is a user's rare choice).
    const Light& l = lights_[std::size_t(i)];
    if (type != LightType::Directional && (l.radiance > 0).any()) emission_on_rays_ = true;
  }
  if (environment_ < 0 || !lights_[std::size_t(environment_)].map) return;
  const Image& map = *lights_[std::size_t(environment_)].map;
  const int w = map.bounds().width(), h = map.bounds().height();
  std::vector<float> weights(std::size_t(w) * std::size_t(h));
  for (int y = 0; y < h; ++y) {
    const float sin_theta = std::sin(kPi * (float(y) + 0.5f) / float(h));
    for (int x = 0; x < w; ++x) {
      const float* p = map.pixel(map.bounds().x0 + x, map.bounds().y0 + y);
      weights[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
          std::max(0.0f, luminance(Rgb(p[0], p[1], p[2]))) * sin_theta;
    }
  }
  environment_distribution_.emplace(weights, w, h);
}

Rgb SceneLights::environment_radiance(const Eigen::Vector3f& d) const {
  const Light& env = lights_[std::size_t(environment_)];
  if (!env.map) return env.radiance;
  const float* p = texel(*env.map, lat_long_position(env.orientation.transpose() * d));
  return env.radiance * Rgb(p[0], p[1], p[2]).max(0.0f);
}

float SceneLights::environment_pdf(const Eigen::Vector3f& d) const {
  if (!environment_distribution_) return 1 / (4 * kPi);
  const Light& env = lights_[std::size_t(environment_)];
  const Eigen::Vector2f xy = lat_long_position(env.orientation.transpose() * d);
  const float sin_theta = std::sin(kPi * xy.y());
  return sin_theta > 0 ? environment_distribution_->pdf(xy) / (2 * kPi * kPi * sin_theta) : 0.0f;
}

LightSample SceneLights::sample(int i, const Eigen::Vector3f& p, const Eigen::Vector2f& u) const {
  const Light& l = lights_[std::size_t(i)];
  LightSample s;
  switch (l.type) {
    case LightType::Directional:
      s.wi = l.direction;
      s.distance = kInfinity;
      s.radiance = l.irradiance;
      s.pdf = 1;
      s.delta = true;
      return s;
    case LightType::Sphere: {
      const Eigen::Vector3f to_centre = l.centre - p;
      const float d2 = to_centre.squaredNorm(), r2 = l.radius * l.radius;
      if (d2 <= r2) return s;
      const float sin2 = r2 / d2, cos_max = std::sqrt(1 - sin2);
      const float one_minus_cos = sin2 / (1 + cos_max);  // 1 − cos θ_max without cancellation
      Eigen::Vector3f t, b;
      const Eigen::Vector3f axis = to_centre / std::sqrt(d2);
      orthonormal_basis(axis, t, b);
      const Eigen::Vector3f local = uniform_cone(u, cos_max);
      s.wi = (local.x() * t + local.y() * b + local.z() * axis).normalized();
      // The nearer root of |p + s wi − c|² = r², clamped for directions grazing the rim.
      const float along = s.wi.dot(to_centre);
      s.distance = along - std::sqrt(std::max(0.0f, along * along - (d2 - r2)));
      s.radiance = l.radiance;
      s.pdf = 1 / (2 * kPi * one_minus_cos);
      return s;
    }
    case LightType::Rect: {
      const Eigen::Vector3f point =
          l.centre + (u.x() - 0.5f) * l.edge_u + (u.y() - 0.5f) * l.edge_v;
      const Eigen::Vector3f area_normal = l.edge_u.cross(l.edge_v);
      const float area = area_normal.norm();
      const Eigen::Vector3f to_light = point - p;
      const float d2 = to_light.squaredNorm();
      if (!(d2 > 0)) return s;
      s.distance = std::sqrt(d2);
      s.wi = to_light / s.distance;
      const float cos_light = -s.wi.dot(area_normal) / area;
      if (cos_light <= 0) return s;
      s.radiance = l.radiance;
      s.pdf = d2 / (area * cos_light);
      return s;
    }
    case LightType::Environment: {
      s.distance = kInfinity;
      if (environment_distribution_) {
        float pdf_xy = 0;
        const Eigen::Vector2f xy = environment_distribution_->sample(u, pdf_xy);
        const float sin_theta = std::sin(kPi * xy.y());
        if (!(sin_theta > 0) || !(pdf_xy > 0)) return s;
        s.wi = l.orientation * lat_long_direction(xy);
        s.pdf = pdf_xy / (2 * kPi * kPi * sin_theta);
      } else {
        s.wi = uniform_sphere(u);
        s.pdf = 1 / (4 * kPi);
      }
      s.radiance = environment_radiance(s.wi);
      return s;
    }
  }
  return s;
}

std::optional<LightHit> SceneLights::hit_sphere(int i, const Ray& ray) const {
  const Light& l = lights_[std::size_t(i)];
  const Eigen::Vector3f oc = ray.origin - l.centre;
  const float a = ray.direction.squaredNorm(), half_b = oc.dot(ray.direction);
  const float c = oc.squaredNorm() - l.radius * l.radius;
  if (c <= 0) return std::nullopt;  // inside the sphere: it emits outward only
  const float discriminant = half_b * half_b - a * c;
  if (discriminant < 0) return std::nullopt;
  const float t = (-half_b - std::sqrt(discriminant)) / a;
  if (t < ray.t_min || t > ray.t_max) return std::nullopt;
  const float d2 = oc.squaredNorm(), r2 = l.radius * l.radius, sin2 = r2 / d2;
  const float one_minus_cos = sin2 / (1 + std::sqrt(1 - sin2));
  return LightHit{i, t, l.radiance, 1 / (2 * kPi * one_minus_cos)};
}

std::optional<LightHit> SceneLights::hit_rect(int i, const Ray& ray) const {
  const Light& l = lights_[std::size_t(i)];
  const Eigen::Vector3f area_normal = l.edge_u.cross(l.edge_v);
  const float facing = ray.direction.dot(area_normal);
  if (facing >= 0) return std::nullopt;  // from behind or along: one-sided
  const float t = (l.centre - ray.origin).dot(area_normal) / facing;
  if (t < ray.t_min || t > ray.t_max) return std::nullopt;
  const Eigen::Vector3f q = ray.origin + t * ray.direction - l.centre;
  // Coordinates along the edges, from the dual basis: q = a edge_u + b edge_v.
  const float uu = l.edge_u.squaredNorm(), vv = l.edge_v.squaredNorm(), uv = l.edge_u.dot(l.edge_v);
  const float qu = q.dot(l.edge_u), qv = q.dot(l.edge_v), det = uu * vv - uv * uv;
  const float a = (qu * vv - qv * uv) / det, b = (qv * uu - qu * uv) / det;
  if (std::abs(a) > 0.5f || std::abs(b) > 0.5f) return std::nullopt;
  const float area = area_normal.norm();
  const float distance = t * ray.direction.norm();
  const float cos_light = -facing / (area * ray.direction.norm());
  return LightHit{i, t, l.radiance, distance * distance / (area * cos_light)};
}

std::optional<LightHit> SceneLights::closest_area_light(const Ray& ray) const {
  std::optional<LightHit> best;
  Ray r = ray;
  for (int i : area_lights_) {
    const std::optional<LightHit> hit =
        lights_[std::size_t(i)].type == LightType::Sphere ? hit_sphere(i, r) : hit_rect(i, r);
    if (hit) {
      best = hit;
      r.t_max = hit->t;
    }
  }
  return best;
}

std::optional<LightHit> SceneLights::environment(const Eigen::Vector3f& direction) const {
  if (environment_ < 0) return std::nullopt;
  return LightHit{environment_, kInfinity, environment_radiance(direction),
                  environment_pdf(direction)};
}

}  // namespace crease::renderer
