// SPDX-License-Identifier: Apache-2.0
// Light sampling (renderer/lights.h) on its own: the next-event estimator of irradiance,
// mean(L cos θ / pdf), against closed forms, and the densities that MIS relies on agreeing
// between sample() and the ray hits.
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "renderer/lights.h"
#include "tests/polygon_irradiance.h"

namespace crease::renderer {
namespace {

constexpr double kPi = std::numbers::pi;

/// The irradiance estimate at `p` (normal +z) from `n` samples of light 0, with its standard
/// error.
std::pair<double, double> estimate_irradiance(const SceneLights& lights, const Eigen::Vector3f& p,
                                              int n) {
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    SampleStream random(0, i, 1, 2);
    const LightSample s = lights.sample(0, p, random.next2());
    const double e = s.pdf > 0 ? s.radiance[0] * std::max(0.0f, s.wi.z()) / s.pdf : 0.0;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n)};
}

Light rect_light() {
  Light rect;
  rect.type = LightType::Rect;
  rect.centre = {0.2f, 0.1f, 1.0f};
  rect.edge_u = {1.2f, 0, 0};
  rect.edge_v = {0, -0.8f, 0};
  rect.radiance = Rgb::Constant(3);
  return rect;
}

using test::polygon_irradiance;

TEST(Lights, RectSamplingEstimatesLambertsPolygonIrradiance) {
  const SceneLights lights({rect_light()});
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1.5f, -0.7f, 0)}) {
    const auto [mean, error] = estimate_irradiance(lights, p, 200000);
    const double truth = polygon_irradiance(rect_light(), p.cast<double>());
    EXPECT_NEAR(mean, truth, 4 * error) << p.transpose();
    std::printf("rect light at (%g, %g): estimate %.5f, Lambert %.5f (standard error %.1e)\n",
                p.x(), p.y(), mean, truth, error);
  }
}

TEST(Lights, SphereSamplingEstimatesThePointSourceLaw) {
  Light sphere;
  sphere.type = LightType::Sphere;
  sphere.centre = {0.3f, 0.2f, 1.2f};
  sphere.radius = 0.4f;
  sphere.radiance = Rgb::Constant(5);
  const SceneLights lights({sphere});
  const auto [mean, error] = estimate_irradiance(lights, Eigen::Vector3f::Zero(), 200000);
  const Eigen::Vector3d to = sphere.centre.cast<double>();
  const double truth = kPi * 5 * std::pow(0.4 / to.norm(), 2) * to.z() / to.norm();
  EXPECT_NEAR(mean, truth, 4 * error + 1e-6 * truth);
}

TEST(Lights, HitDensitiesMatchSampleDensities) {
  // MIS weighs a BSDF-sampled ray that reaches a light by the density sample() gives the same
  // direction: the two must agree. (The sphere is off to the side: lights do not occlude here.)
  Light sphere;
  sphere.type = LightType::Sphere;
  sphere.centre = {-1.5f, 0.5f, 0.8f};
  sphere.radius = 0.4f;
  const SceneLights lights({rect_light(), sphere});
  const Eigen::Vector3f p(0.1f, -0.2f, 0);
  for (int light : {0, 1})
    for (int i = 0; i < 50; ++i) {
      SampleStream random(0, i, light, 0);
      const LightSample s = lights.sample(light, p, random.next2());
      ASSERT_GT(s.pdf, 0);
      const std::optional<LightHit> hit = lights.hit_area_light({p, s.wi, 0, 1e30f});
      ASSERT_TRUE(hit);
      EXPECT_EQ(hit->light, light);
      EXPECT_NEAR(hit->pdf, s.pdf, 1e-3 * s.pdf);
      EXPECT_NEAR(hit->t, s.distance, 1e-4 * s.distance);
    }
}

TEST(Lights, EnvironmentMapDensityIntegratesToOne) {
  // Σ over a fine grid of directions of pdf(ω) dω = 1, and sample() returns that pdf.
  auto map = std::make_shared<Image>(Rect::from_size(16, 8), 4, 1.0f);
  map->at(5, 2, 0) = map->at(5, 2, 1) = map->at(5, 2, 2) = 50;
  Light sky;
  sky.type = LightType::Environment;
  sky.map = map;
  const SceneLights lights({sky});
  double total = 0;
  const int n = 256;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < 2 * n; ++i) {
      const double theta = kPi * (j + 0.5) / n, phi = 2 * kPi * ((i + 0.5) / (2 * n) - 0.5);
      const Eigen::Vector3f d(float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)),
                              float(std::sin(theta) * std::cos(phi)));
      total += lights.environment(d)->pdf * std::sin(theta) * (kPi / n) * (2 * kPi / (2 * n));
    }
  EXPECT_NEAR(total, 1.0, 1e-3);
  for (int i = 0; i < 20; ++i) {
    SampleStream random(0, i, 0, 0);
    const LightSample s = lights.sample(0, Eigen::Vector3f::Zero(), random.next2());
    EXPECT_NEAR(lights.environment(s.wi)->pdf, s.pdf, 1e-3 * s.pdf);
  }
}

}  // namespace
}  // namespace crease::renderer
