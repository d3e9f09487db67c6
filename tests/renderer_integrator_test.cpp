// SPDX-License-Identifier: Apache-2.0
// The path tracer (renderer/integrator.h) against analytic radiance: the white furnace, the
// cosine law, normal and detail maps, Lambert's polygon formula for a rect light and the
// point-source law of a sphere light under all three light-sampling strategies, and determinism.
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "renderer/integrator.h"
#include "renderer/materials.h"
#include "renderer/subsurface.h"
#include "tests/expect_error.h"
#include "tests/polygon_irradiance.h"
#include "tests/synthetic_meshes.h"

namespace crease::renderer {
namespace {

constexpr double kPi = std::numbers::pi;

Scene one_mesh_scene(const Camera& camera, Mesh mesh, Material material, std::vector<Light> lights,
                     Subdivision subdivision = {}) {
  Scene scene;
  scene.camera = camera;
  scene.meshes.push_back({"test mesh", std::move(mesh), subdivision, 0});
  scene.materials.push_back(std::move(material));
  scene.lights = std::move(lights);
  return scene;
}

Light directional(const Eigen::Vector3f& toward, float irradiance) {
  Light l;
  l.type = LightType::Directional;
  l.direction = toward.normalized();
  l.irradiance = Rgb::Constant(irradiance);
  return l;
}

Image render_image(const RenderScene& scene, const AovLayout& layout, const RenderOptions& o) {
  const Rect image = Rect::from_size(scene.camera().width, scene.camera().height);
  Image out(image, layout.channels());
  render(scene, layout, o, image, out);
  return out;
}

/// A constant texture of 4 × 4 texels.
TextureMap constant_map(const Eigen::Vector4f& value) {
  auto image = std::make_shared<Image>(Rect::from_size(4, 4), 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 4; ++c) image->at(x, y, c) = value[c];
  return {image};
}

/// The mean and standard deviation of values, and the standard error of their mean.
struct Stats {
  double mean = 0, sd = 0;
  int n = 0;
  double error() const { return sd / std::sqrt(std::max(1, n)); }
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  s.n = int(v.size());
  for (double x : v) s.mean += x / double(v.size());
  for (double x : v)
    s.sd += (x - s.mean) * (x - s.mean) / double(std::max<std::size_t>(1, v.size() - 1));
  s.sd = std::sqrt(s.sd);
  return s;
}

// A light's AOV layer is its name: a name an AOV or another light already has would give an EXR
// two channels of one name, so it is bad input naming the light.
TEST(AovLayout, LightNamesMustNotClashWithOtherChannels) {
  Light key = directional({0, 0, 1}, 1), albedo = key, again = key;
  key.name = "key";
  albedo.name = "albedo";
  again.name = "key";
  const AovLayout fine({"albedo", "lights"}, {key});
  EXPECT_EQ(fine.channel_names(),
            (std::vector<std::string>{"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B",
                                      "key.R", "key.G", "key.B"}));
  // Without the albedo AOV a light may be called so; without "lights" any name is fine.
  EXPECT_EQ(AovLayout({"lights"}, {albedo}).channels(), 7);
  EXPECT_EQ(AovLayout({"albedo"}, {albedo, albedo}).channels(), 7);
  std::string message;
  EXPECT_EQ(test::error_kind_of(
                [&] {
                  AovLayout({"albedo", "lights"}, {key, albedo});
                },
                &message),
            ErrorKind::BadInput);
  EXPECT_NE(message.find("light \"albedo\""), std::string::npos) << message;
  EXPECT_EQ(test::error_kind_of(
                [&] {
                  AovLayout({"lights"}, {key, again});
                },
                &message),
            ErrorKind::BadInput);
  EXPECT_NE(message.find("light \"key\""), std::string::npos) << message;
}

/// An albedo-1 Lambertian cube, Catmull-Clark refined to `level`, inside a uniform white
/// environment, seen by a size × size camera.
RenderScene furnace_scene(int level, int size) {
  Material white;
  white.albedo = Rgb::Ones();
  Light sky;
  sky.type = LightType::Environment;
  sky.radiance = Rgb::Ones();
  return RenderScene(one_mesh_scene(look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 30, size, size),
                                    test::cube_mesh(1), white, {sky},
                                    {SubdivScheme::Catmark, level, {}}));
}

TEST(Integrator, WhiteFurnace) {
  // An albedo-1 Lambertian, closed and convex (the Catmull-Clark limit of a cube), inside a
  // uniform white environment reflects exactly what arrives: radiance 1 everywhere, whatever
  // the number of bounces. The sphere pixels' mean must be within 4 standard errors of 1.
  const RenderScene scene = furnace_scene(3, 24);
  const AovLayout layout({}, {});
  RenderOptions o;
  o.samples = 16;
  o.max_depth = 8;
  const Image image = render_image(scene, layout, o);
  std::vector<double> values;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      if (image.at(x, y, 3) < 1) continue;
      values.push_back(image.at(x, y, 0));  // grey: G and B are the same samples
    }
  const Stats s = stats(values);
  ASSERT_GT(s.n, 100);
  EXPECT_NEAR(s.mean, 1.0, 4 * s.error() + 1e-6) << "sd " << s.sd;
  RecordProperty("furnace_error", std::to_string(s.mean - 1));
  std::printf("white furnace: mean %.5f (error %.2e, standard error %.2e)\n", s.mean, s.mean - 1,
              s.error());
}

TEST(Integrator, CoarseShadingNormalsNeitherDarkenSilhouettesNorGainEnergy) {
  // The white furnace on a coarse mesh (a cube refined once: flat facets under the limit
  // surface's smooth normals), where at the silhouette the shading normal faces away from the
  // viewer while the facet faces it. The bent shading normal keeps those pixels lit; the mean
  // stays at most 1 (no energy gained) and the silhouette's pixels, fully covered ones beside
  // the background, within 2% of the interior's.
  const RenderScene scene = furnace_scene(1, 48);
  RenderOptions o;
  o.samples = 64;
  o.max_depth = 8;
  const Image image = render_image(scene, AovLayout({}, {}), o);
  std::vector<double> all, rim;
  for (int y = 1; y < 47; ++y)
    for (int x = 1; x < 47; ++x) {
      if (image.at(x, y, 3) < 1) continue;
      all.push_back(image.at(x, y, 0));
      bool edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) edge = edge || image.at(x + dx, y + dy, 3) < 1;
      if (edge) rim.push_back(image.at(x, y, 0));
    }
  const Stats a = stats(all), r = stats(rim);
  std::printf("coarse furnace: mean %.4f (standard error %.1e), silhouette %.4f (%.1e, %d px)\n",
              a.mean, a.error(), r.mean, r.error(), r.n);
  ASSERT_GT(r.n, 40);
  EXPECT_LT(a.mean, 1.0 + 4 * a.error());
  EXPECT_GT(r.mean, 0.98 * a.mean);
}

TEST(Integrator, CoarseSphereSilhouetteFollowsTheLimitSpheresLambertShading) {
  // A sphere of 16 × 32 quads with the exact sphere's normals at its vertices (as an OBJ's
  // normals), no subdivision, under a directional light from the side: toward the silhouette,
  // where the interpolated normal may face away from the viewer, the radiance must still be
  // Lambert's of the limit sphere, albedo/π · E · n·l, with n the exact sphere's normal where the
  // pixel centre's ray meets it: within 2% over the band n·v < 0.2 of the lit side.
  Mesh sphere = test::uv_sphere(1, 16, 32);
  sphere.normals = sphere.positions;
  sphere.normal_indices = sphere.position_indices;
  const float albedo = 0.6f, irradiance = 3;
  const Eigen::Vector3f l = Eigen::Vector3f(1, 0.3f, 0.2f).normalized();
  Material m;
  m.albedo = Rgb::Constant(albedo);
  const Camera camera = look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 26, 160, 160);
  const RenderScene scene(
      one_mesh_scene(camera, sphere, m, {directional(l, irradiance)}, {SubdivScheme::None, 0, {}}));
  RenderOptions o;
  o.preview = true;
  const Image image = render_image(scene, AovLayout({}, {}), o);
  double sum = 0, worst = 0;
  int band = 0;
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 160; ++x) {
      const Eigen::Vector3d d =
          (camera.R.transpose() * camera.K.inverse() * Eigen::Vector3d(x + 0.5, y + 0.5, 1))
              .normalized();
      const Eigen::Vector3d c = camera.centre();
      const double b = c.dot(d), disc = b * b - (c.squaredNorm() - 1);
      if (disc <= 0 || image.at(x, y, 3) < 1) continue;
      const Eigen::Vector3d n = c + (-b - std::sqrt(disc)) * d;
      const double cos_l = n.dot(l.cast<double>());
      if (n.dot(-d) >= 0.2 || cos_l < 0.3) continue;
      const double expected = albedo / kPi * irradiance * cos_l;
      const double error = std::abs(image.at(x, y, 0) - expected) / expected;
      sum += error;
      worst = std::max(worst, error);
      ++band;
    }
  ASSERT_GT(band, 40);
  std::printf("coarse sphere's silhouette band: %d px, mean %.2f%%, worst %.2f%% from Lambert\n",
              band, 100 * sum / band, 100 * worst);
  EXPECT_LT(sum / band, 0.02);
}

TEST(ShadingNormal, BentJustEnoughForTheMirrorDirectionToClearTheFacet) {
  const Eigen::Vector3f ng = Eigen::Vector3f::UnitZ();
  SampleStream random(0, 0, 0, 0);
  int bent = 0;
  for (int i = 0; i < 2000; ++i) {
    // Views from 0.5° to 90° above the facet; shading normals up to 60° from it.
    const Eigen::Vector2f u = random.next2(), v = random.next2();
    const float view = float(0.5 + 89.5 * u.x()) * float(kPi / 180), phi = float(2 * kPi * u.y());
    const Eigen::Vector3f wo(std::cos(view) * std::cos(phi), std::cos(view) * std::sin(phi),
                             std::sin(view));
    const float tilt = float(kPi / 3 * v.x()), psi = float(2 * kPi * v.y());
    const Eigen::Vector3f n(std::sin(tilt) * std::cos(psi), std::sin(tilt) * std::sin(psi),
                            std::cos(tilt));
    const Eigen::Vector3f m = valid_reflection_normal(n, ng, wo);
    const float margin = std::min(0.01f, 0.9f * wo.z());
    const Eigen::Vector3f r = 2 * wo.dot(m) * m - wo;
    EXPECT_NEAR(m.norm(), 1, 1e-5f);
    EXPECT_GE(r.z(), margin - 1e-4f) << i;
    EXPECT_GT(wo.dot(m), 0) << i;  // the view is above the bent normal's hemisphere
    if ((2 * wo.dot(n) * n - wo).z() >= margin) {
      EXPECT_EQ(m, n) << i;  // already valid: untouched
    } else {
      ++bent;
      // In the plane of n and ng, between them, and no further than needed: just at the margin.
      EXPECT_NEAR(m.dot(n.cross(ng).normalized()), 0, 1e-4f) << i;
      EXPECT_GE(m.z(), n.z() - 1e-6f) << i;
      EXPECT_NEAR(r.z(), margin, 2e-3f) << i;
    }
  }
  EXPECT_GT(bent, 100);
}

TEST(Integrator, LambertSphereFollowsTheCosineLaw) {
  // Preview (direct light, pixel centres): L = albedo/π · E · max(0, N·l) with N the exact
  // sphere's normal where the pixel's ray meets it; the tessellation (64 × 128 quads) moves the
  // surface by < 1e-3 of the radius, hence the tolerance.
  const float albedo = 0.6f, irradiance = 3;
  const Eigen::Vector3f l = Eigen::Vector3f(0.5f, 0.6f, 0.8f).normalized();
  Material m;
  m.albedo = Rgb::Constant(albedo);
  const Camera camera = look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30, 40, 40);
  const RenderScene scene(
      one_mesh_scene(camera, test::uv_sphere(1, 64, 128), m, {directional(l, irradiance)}));
  const AovLayout layout({"N"}, {});
  RenderOptions o;
  o.preview = true;
  const Image image = render_image(scene, layout, o);
  const int normal = layout.offset(AovKind::Normal);
  double worst = 0;
  int checked = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      // The pixel centre's ray against the exact unit sphere.
      const Eigen::Vector3d d =
          (camera.R.transpose() * camera.K.inverse() * Eigen::Vector3d(x + 0.5, y + 0.5, 1))
              .normalized();
      const Eigen::Vector3d o3 = camera.centre();
      const double b = o3.dot(d), c = o3.squaredNorm() - 1, disc = b * b - c;
      if (disc <= 0) continue;
      const Eigen::Vector3d n = o3 + (-b - std::sqrt(disc)) * d;
      if (n.dot(-d) < 0.3) continue;  // the silhouette, where the tessellation shows
      ASSERT_EQ(image.at(x, y, 3), 1.0f);
      const double expected = albedo / kPi * irradiance * std::max(0.0, n.dot(l.cast<double>()));
      worst = std::max(worst, std::abs(image.at(x, y, 0) - expected));
      // The radiance follows the rendered normal exactly, and that normal is the sphere's.
      const Eigen::Vector3d rendered(image.at(x, y, normal), image.at(x, y, normal + 1),
                                     image.at(x, y, normal + 2));
      EXPECT_NEAR(image.at(x, y, 1),
                  albedo / kPi * irradiance * std::max(0.0, rendered.dot(l.cast<double>())), 1e-5);
      EXPECT_NEAR((rendered - n).norm(), 0, 2e-3);
      ++checked;
    }
  EXPECT_GT(checked, 300);
  EXPECT_LT(worst, 2e-3 * albedo / kPi * irradiance) << "largest |L − L_exact|";
  std::printf("cosine law: largest error %.3e of the peak %.3e over %d pixels\n", worst,
              albedo / kPi * irradiance, checked);
}

/// A square facing +z whose UV axes are turned by 90°: dP/du = +y, dP/dv = −x, so the tangent
/// frame (nodes/mesh/tangent_frame.h) is T = +y, B = −x, N = +z.
Mesh turned_plane() {
  return test::grid_mesh(
      [](const Eigen::Vector2d& uv) { return Eigen::Vector3d(0.5 - uv.y(), uv.x() - 0.5, 0); }, 1);
}

Eigen::Vector3d turned_to_world(const Eigen::Vector3d& t) {
  return t.x() * Eigen::Vector3d::UnitY() - t.y() * Eigen::Vector3d::UnitX() +
         t.z() * Eigen::Vector3d::UnitZ();
}

/// The plane's centre pixel rendered in preview; returns (radiance R, the shading normal).
std::pair<double, Eigen::Vector3d> plane_centre(const Material& m, const Eigen::Vector3f& l,
                                                float irradiance) {
  const RenderScene scene(one_mesh_scene(look_at({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 10, 9, 9),
                                         turned_plane(), m, {directional(l, irradiance)}));
  const AovLayout layout({"N"}, {});
  RenderOptions o;
  o.preview = true;
  const Image image = render_image(scene, layout, o);
  const int n = layout.offset(AovKind::Normal);
  return {image.at(4, 4, 0), {image.at(4, 4, n), image.at(4, 4, n + 1), image.at(4, 4, n + 2)}};
}

TEST(Integrator, TangentSpaceNormalMapShadesAsItsNormalsPredict) {
  const Eigen::Vector3d tangent_normal = Eigen::Vector3d(0.3, -0.4, 0.866).normalized();
  const Eigen::Vector3f l = Eigen::Vector3f(-0.2f, 0.5f, 0.8f).normalized();
  Material m;
  m.albedo = Rgb::Constant(0.5f);
  m.normal_map = constant_map(
      {float(tangent_normal.x()), float(tangent_normal.y()), float(tangent_normal.z()), 1});
  const auto [radiance, normal] = plane_centre(m, l, 2);
  const Eigen::Vector3d world = turned_to_world(tangent_normal);
  EXPECT_NEAR((normal - world).norm(), 0, 1e-6);
  EXPECT_NEAR(radiance, 0.5 / kPi * 2 * world.dot(l.cast<double>()), 1e-6);
}

TEST(Integrator, DetailMapBendsTheNormalInTangentSpace) {
  // D at weight w = strength × A: normalize(N_t + w D) (add); at w = 1 rnm is the same.
  const Eigen::Vector3d d(0.2, 0.1, -0.05);
  const Eigen::Vector3f l = Eigen::Vector3f(0.3f, 0.3f, 0.9f).normalized();
  for (DetailMode mode : {DetailMode::Add, DetailMode::Rnm})
    for (float strength : {1.0f, 0.5f}) {
      if (mode == DetailMode::Rnm && strength != 1) continue;
      const float validity = mode == DetailMode::Add ? 0.5f : 1.0f;
      Material m;
      m.detail.map = constant_map({float(d.x()), float(d.y()), float(d.z()), validity});
      m.detail.strength = strength;
      m.detail.mode = mode;
      const auto [radiance, normal] = plane_centre(m, l, 1);
      const Eigen::Vector3d expected =
          turned_to_world((Eigen::Vector3d::UnitZ() + validity * strength * d).normalized());
      EXPECT_NEAR((normal - expected).norm(), 0, 1e-6) << "strength " << strength;
      EXPECT_NEAR(radiance, 0.8 / kPi * expected.dot(l.cast<double>()), 1e-6);
    }
}

TEST(Integrator, SubsurfaceExitsShadeWithTheNormalMap) {
  // Skin with its random walk under a light 50° off the plane's normal, toward the tangent T;
  // a constant normal map tilts the shading normal by 25° toward the light, or away from it.
  // The light leaves through the exit's Lambertian, so the diffuse radiance scales as
  // cos(n_mapped, l) / cos(n, l): cos 25° / cos 50° = 1.41 toward, cos 75° / cos 50° = 0.40
  // away (the walk itself, in a medium of high albedo, forgets the tilted entry's direction).
  const double a = 50 * kPi / 180, tilt = 25 * kPi / 180;
  const Eigen::Vector3f l = turned_to_world({std::sin(a), 0, std::cos(a)}).cast<float>();
  const auto diffuse = [&](std::optional<double> tilted) {
    Material m;
    m.type = MaterialType::Skin;
    m.albedo = Rgb::Constant(0.8f);
    m.mean_free_path = Rgb::Constant(0.01f);
    if (tilted)
      m.normal_map = constant_map({float(std::sin(*tilted)), 0, float(std::cos(*tilted)), 1});
    const RenderScene scene(one_mesh_scene(look_at({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 5, 9, 9),
                                           turned_plane(), m, {directional(l, 1)}));
    const AovLayout layout({"diffuse"}, {});
    RenderOptions o;
    o.samples = 256;
    o.max_depth = 8;
    const Image image = render_image(scene, layout, o);
    const int c = layout.offset(AovKind::Diffuse);
    double sum = 0;
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 9; ++x) sum += image.at(x, y, c) / 81;
    return sum;
  };
  const double flat = diffuse(std::nullopt);
  ASSERT_GT(flat, 0);
  const double toward = diffuse(tilt) / flat, away = diffuse(-tilt) / flat;
  std::printf("subsurface exit under a tilted normal map: %.3f toward (%.3f), %.3f away (%.3f)\n",
              toward, std::cos(a - tilt) / std::cos(a), away, std::cos(a + tilt) / std::cos(a));
  EXPECT_NEAR(toward, std::cos(a - tilt) / std::cos(a), 0.05);
  EXPECT_NEAR(away, std::cos(a + tilt) / std::cos(a), 0.05);
}

/// Per-pixel analytic radiance of a Lambertian floor (z = 0) of albedo `albedo` under one light,
/// rendered with one strategy: returns the z-statistic of the mean difference to the truth.
struct Agreement {
  Stats difference;  ///< rendered − analytic, over the floor's pixels
  double mean_truth = 0;
  std::vector<double> differences;  ///< per floor pixel
};

template <class Truth>
Agreement floor_agreement(const Light& light, LightSampling sampling, Truth&& truth,
                          int samples = 64, Sampler sampler = Sampler::sobol) {
  const float albedo = 0.5f;
  Material m;
  m.albedo = Rgb::Constant(albedo);
  const Camera camera = look_at({0, -3, 3}, {0, 0, 0}, {0, 0, 1}, 50, 32, 24);
  const RenderScene scene(one_mesh_scene(camera,
                                         test::grid_mesh(
                                             [](const Eigen::Vector2d& uv) {
                                               return Eigen::Vector3d(4 * uv.x() - 2,
                                                                      4 * uv.y() - 2, 0);
                                             },
                                             1),
                                         m, {light}));
  const AovLayout layout({}, {});
  RenderOptions o;
  o.samples = samples;
  o.max_depth = 1;
  o.sampling = sampling;
  o.sampler = sampler;
  o.preview = false;
  const Image image = render_image(scene, layout, o);
  std::vector<double> difference;
  Agreement a;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      if (image.at(x, y, 3) < 1) continue;
      // The truth averaged over the pixel's footprint (8 × 8 points), as the box filter does.
      double expected = 0;
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
          const Eigen::Vector3d d = camera.R.transpose() * camera.K.inverse() *
                                    Eigen::Vector3d(x + (i + 0.5) / 8, y + (j + 0.5) / 8, 1);
          const Eigen::Vector3d p = camera.centre() - camera.centre().z() / d.z() * d;
          expected += albedo / kPi * truth(p) / 64;
        }
      difference.push_back(image.at(x, y, 0) - expected);
      a.mean_truth += expected;
    }
  a.difference = stats(difference);
  a.mean_truth /= std::max(1, a.difference.n);
  a.differences = difference;
  return a;
}

void expect_agreement(const char* what, const Light& light,
                      const std::function<double(const Eigen::Vector3d&)>& irradiance) {
  for (LightSampling s : {LightSampling::Mis, LightSampling::LightOnly, LightSampling::BsdfOnly}) {
    const Agreement a = floor_agreement(light, s, irradiance);
    ASSERT_GT(a.difference.n, 300);
    EXPECT_NEAR(a.difference.mean, 0, 4 * a.difference.error()) << what << " strategy " << int(s);
    std::printf("%s, strategy %d: mean error %+.2e (standard error %.2e, mean radiance %.3e)\n",
                what, int(s), a.difference.mean, a.difference.error(), a.mean_truth);
  }
}

TEST(Integrator, SphereLightAgreesUnderEveryStrategy) {
  // A sphere wholly above a point's horizon lights it as a point source of the same power:
  // E = π L (r/d)² cos θ.
  Light sphere;
  sphere.type = LightType::Sphere;
  sphere.centre = {0.3f, 0.2f, 1.2f};
  sphere.radius = 0.4f;
  sphere.radiance = Rgb::Constant(5);
  expect_agreement("sphere light", sphere, [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d to = sphere.centre.cast<double>() - p;
    const double d = to.norm();
    return kPi * 5 * std::pow(0.4 / d, 2) * to.z() / d;
  });
}

/// A rect light of radiance 3 a unit above the floor, shining down (edge_u × edge_v = −z).
Light floor_rect_light() {
  Light rect;
  rect.type = LightType::Rect;
  rect.centre = {0, 0.2f, 1.0f};
  rect.edge_u = {1.2f, 0, 0};
  rect.edge_v = {0, -0.8f, 0};
  rect.radiance = Rgb::Constant(3);
  return rect;
}

TEST(Integrator, RectLightAgreesUnderEveryStrategy) {
  // Lambert's formula for a polygon of radiance L: E = L/2 Σ_edges Θ_k (n · u_k), Θ_k the angle
  // the edge subtends and u_k the unit normal of the plane through the point and the edge.
  const Light rect = floor_rect_light();
  expect_agreement("rect light", rect,
                   [&](const Eigen::Vector3d& p) { return test::polygon_irradiance(rect, p); });
}

TEST(Integrator, SobolErrorFallsFasterThanOneOverRootSpp) {
  // The rect light over the floor: per pixel a smooth integral over the pixel and the light.
  // The RMSE against Lambert's formula from 4 to 64 samples: 4× less for independent numbers
  // (1/√spp); the stratified sampler measurably more, with no bias over the floor.
  const Light rect = floor_rect_light();
  const auto truth = [&](const Eigen::Vector3d& p) { return test::polygon_irradiance(rect, p); };
  double rmse[2][2];
  for (Sampler sampler : {Sampler::sobol, Sampler::independent})
    for (int k = 0; k < 2; ++k) {
      const Agreement a =
          floor_agreement(rect, LightSampling::LightOnly, truth, k ? 64 : 4, sampler);
      double sum = 0;
      for (double d : a.differences) sum += d * d;
      rmse[int(sampler)][k] = std::sqrt(sum / double(a.differences.size())) / a.mean_truth;
      EXPECT_NEAR(a.difference.mean, 0, 4 * a.difference.error()) << int(sampler) << " " << k;
    }
  const double sobol = rmse[int(Sampler::sobol)][0] / rmse[int(Sampler::sobol)][1];
  const double independent =
      rmse[int(Sampler::independent)][0] / rmse[int(Sampler::independent)][1];
  std::printf(
      "rect light, relative RMSE at 4 and 64 spp: sobol %.2e %.2e (%.1f×), independent "
      "%.2e %.2e (%.1f×)\n",
      rmse[0][0], rmse[0][1], sobol, rmse[1][0], rmse[1][1], independent);
  EXPECT_NEAR(independent, 4.0, 1.0);
  EXPECT_GT(sobol, 6.0);
  EXPECT_LT(rmse[int(Sampler::sobol)][1], rmse[int(Sampler::independent)][1] / 1.5);
}

TEST(Integrator, EnvironmentMapAgreesUnderEveryStrategy) {
  // A 2:1 lat-long sky, dim, with a bright warm patch high in the +z half and a cool band at
  // the horizon: importance sampling (light-only) and BSDF sampling estimate the same integral,
  // so the floor's mean radiance must agree between the strategies within their noise.
  auto map = std::make_shared<Image>(Rect::from_size(32, 16), 4, 1.0f);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) {
      float* p = map->pixel(x, y);
      const bool sun = x >= 14 && x < 18 && y >= 3 && y < 5, band = y == 7 || y == 8;
      p[0] = sun ? 40.0f : band ? 0.2f : 0.5f;
      p[1] = sun ? 30.0f : band ? 0.4f : 0.5f;
      p[2] = sun ? 20.0f : band ? 0.9f : 0.5f;
    }
  Light sky;
  sky.type = LightType::Environment;
  sky.map = map;
  std::vector<double> radiance[3];
  for (LightSampling s : {LightSampling::Mis, LightSampling::LightOnly, LightSampling::BsdfOnly})
    radiance[int(s)] =
        floor_agreement(sky, s, [](const Eigen::Vector3d&) { return 0.0; }).differences;
  for (int k : {1, 2}) {
    ASSERT_EQ(radiance[k].size(), radiance[0].size());
    ASSERT_GT(radiance[0].size(), 300u);
    std::vector<double> difference(radiance[0].size());
    for (std::size_t i = 0; i < difference.size(); ++i)
      difference[i] = radiance[k][i] - radiance[0][i];
    // Per pixel the two estimates share the expectation: their differences average to 0.
    const Stats d = stats(difference);
    EXPECT_NEAR(d.mean, 0, 4 * d.error()) << "strategy " << k;
    std::printf("environment map: strategy %d minus MIS %+.2e (standard error %.2e)\n", k, d.mean,
                d.error());
  }
}

/// Skin on a refined cube under a sky and a sphere light: subsurface, two GGX lobes, maps.
Scene skin_cube_scene(int width, int height) {
  Material skin;
  skin.type = MaterialType::Skin;
  skin.albedo = {0.8f, 0.5f, 0.4f};
  skin.mean_free_path = Rgb::Constant(0.3f);
  skin.detail.map = constant_map({0.1f, 0, 0, 1});
  Light sky;
  sky.type = LightType::Environment;
  sky.name = "sky";
  sky.radiance = {0.3f, 0.4f, 0.5f};
  Light sphere;
  sphere.type = LightType::Sphere;
  sphere.name = "sphere";
  sphere.centre = {2, 2, 2};
  sphere.radius = 0.5f;
  sphere.radiance = Rgb::Constant(8);
  return one_mesh_scene(look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 35, width, height),
                        test::cube_mesh(1), skin, {sky, sphere}, {SubdivScheme::Catmark, 2, {}});
}

/// The whole image of `o` at one thread (with its stats), after checking that two threads, and
/// a band of the image on its own, render the same bits.
Image render_deterministic(const RenderScene& scene, const AovLayout& layout,
                           const RenderOptions& o, RenderStats* stats = nullptr) {
  const Rect image = Rect::from_size(scene.camera().width, scene.camera().height);
  Image one(image, layout.channels()), two(image, layout.channels());
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    const RenderStats s = render(scene, layout, o, image, one);
    if (stats) *stats = s;
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    render(scene, layout, o, image, two);
  }
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(float)), 0);
  const Rect band{3, 5, 17, 9};
  Image part(band, layout.channels());
  render(scene, layout, o, band, part);
  for (int y = band.y0; y < band.y1; ++y)
    EXPECT_EQ(std::memcmp(part.pixel(band.x0, y), one.pixel(band.x0, y),
                          std::size_t(band.width() * layout.channels()) * sizeof(float)),
              0);
  return one;
}

TEST(Integrator, AdaptiveSamplingStopsConvergedPixelsAndKeepsTheImage) {
  // The background (the sky seen directly: one value whatever the sample) converges at
  // min_samples; the cube's pixels take more. The image agrees with the full render within its
  // noise, is the same for one and two threads and a region, and its AOVs still split its beauty.
  Scene s = skin_cube_scene(24, 20);
  const RenderScene scene(s);
  const AovLayout layout(AovLayout::default_names(), s.lights);
  RenderOptions full;
  full.samples = 64;
  RenderOptions adaptive = full;
  adaptive.adaptive = Adaptive{0.02f, 8};
  const Rect image = Rect::from_size(24, 20);
  Image reference(image, layout.channels());
  const RenderStats all = render(scene, layout, full, image, reference);
  RenderStats fewer;
  const Image one = render_deterministic(scene, layout, adaptive, &fewer);
  EXPECT_EQ(all.samples, 64LL * 24 * 20);
  EXPECT_LT(fewer.samples, all.samples * 3 / 4);
  EXPECT_GT(fewer.samples, 8LL * 24 * 20);
  std::printf("adaptive: %lld of %lld samples\n", fewer.samples, all.samples);
  // Against the full render: the mean difference over the image within its noise, and
  // diffuse + specular = beauty per pixel on the cube.
  std::vector<double> difference;
  const int d = layout.offset(AovKind::Diffuse), sp = layout.offset(AovKind::Specular);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 24; ++x) {
      difference.push_back(one.at(x, y, 0) - reference.at(x, y, 0));
      if (one.at(x, y, 3) == 1) {
        EXPECT_NEAR(one.at(x, y, d) + one.at(x, y, sp), one.at(x, y, 0),
                    1e-4f * (1 + one.at(x, y, 0)));
      }
    }
  const Stats st = stats(difference);
  EXPECT_NEAR(st.mean, 0, 4 * st.error() + 1e-6);
}

TEST(Integrator, ReusedCameraHitsGiveTheImageOfARenderFromScratch) {
  // Two renders of one geometry and camera under different lights and materials: the second
  // finds every camera hit in the store and is bit for bit the render without it.
  const Scene s = skin_cube_scene(20, 16);
  const auto geometry = std::make_shared<const SceneGeometry>(std::vector<SceneMesh>(s.meshes));
  Scene second = s;
  second.lights[1].centre = {-2, 1, 2};  // the sphere light moved
  second.materials[0].albedo = {0.4f, 0.6f, 0.7f};
  const RenderScene a(s, geometry), b(second, geometry);
  const AovLayout layout(AovLayout::default_names(), s.lights);
  PrimaryHits store;
  RenderOptions o;
  o.samples = 4;
  o.primary_hits = &store;
  const Rect image = Rect::from_size(20, 16);
  Image first(image, layout.channels()), reused(image, layout.channels()),
      fresh(image, layout.channels());
  EXPECT_EQ(render(a, layout, o, image, first).reused, 0);
  const RenderStats stats_b = render(b, layout, o, image, reused);
  EXPECT_EQ(stats_b.reused, 4LL * 20 * 16);
  RenderOptions plain = o;
  plain.primary_hits = nullptr;
  render(b, layout, plain, image, fresh);
  EXPECT_EQ(std::memcmp(reused.data(), fresh.data(), fresh.size() * sizeof(float)), 0);
  // Another camera, or other geometry, is traced again.
  Scene moved = second;
  moved.camera = look_at({0.5, 0, 4}, {0, 0, 0}, {0, 1, 0}, 35, 20, 16);
  EXPECT_EQ(render(RenderScene(moved, geometry), layout, o, image, reused).reused, 0);
  EXPECT_EQ(render(RenderScene(second), layout, o, image, reused).reused, 0);
  // Previews also keep each pixel's light from each light and its shading point: with one
  // light moved, then the materials changed, then nothing changed, then the sphere light in
  // front of the cube with the first materials again (the pixels behind it shade nothing),
  // then moved away (they shade the first materials, not the last points kept there), each is
  // the bits of a preview from scratch.
  {
    RenderOptions preview;
    preview.preview = true;
    PrimaryHits preview_store;
    RenderOptions kept = preview;
    kept.primary_hits = &preview_store;
    Scene sphere_moved = s;
    sphere_moved.lights[1].centre = {-2, 1, 2};
    Scene repainted = sphere_moved;
    repainted.materials[0].albedo = {0.3f, 0.3f, 0.9f};
    Scene in_front = s;
    in_front.lights[1].centre = {0, 0, 2.5f};
    in_front.lights[1].radius = 0.3f;
    render(a, layout, kept, image, first);
    for (const Scene* next : std::initializer_list<const Scene*>{&sphere_moved, &repainted,
                                                                 &repainted, &in_front, &s}) {
      const RenderScene scene(*next, geometry);
      render(scene, layout, kept, image, reused);
      render(scene, layout, preview, image, fresh);
      EXPECT_EQ(std::memcmp(reused.data(), fresh.data(), fresh.size() * sizeof(float)), 0);
      if (next == &in_front) {
        EXPECT_EQ(fresh.at(10, 8, 0), 8.0f);  // the light itself, seen over the cube
      }
    }
  }
  // And with adaptive sampling too, where the first render skipped converged pixels.
  o.adaptive = Adaptive{0.05f, 2};
  plain.adaptive = o.adaptive;
  PrimaryHits adaptive_store;
  o.primary_hits = &adaptive_store;
  render(a, layout, o, image, first);
  render(b, layout, o, image, reused);
  render(b, layout, plain, image, fresh);
  EXPECT_EQ(std::memcmp(reused.data(), fresh.data(), fresh.size() * sizeof(float)), 0);
}

TEST(Integrator, ImagesAreBitIdenticalForOneAndTwoThreads) {
  // Skin (two GGX lobes and the subsurface walk) with maps, under an environment and a sphere,
  // with either sampler.
  const Scene s = skin_cube_scene(20, 16);
  const RenderScene scene(s);
  const AovLayout layout(AovLayout::default_names(), s.lights);
  for (Sampler sampler : {Sampler::sobol, Sampler::independent}) {
    SCOPED_TRACE(sampler == Sampler::sobol ? "sobol" : "independent");
    RenderOptions o;
    o.samples = 4;
    o.sampler = sampler;
    render_deterministic(scene, layout, o);
  }
}

TEST(Integrator, AovsSplitTheBeauty) {
  // diffuse + specular = beauty on surfaces (nothing there is emission seen directly).
  Material skin;
  skin.type = MaterialType::Skin;
  Light key = directional({0.3f, 0.5f, 1}, 2);
  key.name = "key";
  const RenderScene scene(one_mesh_scene(look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 35, 12, 12),
                                         test::cube_mesh(1), skin, {key},
                                         {SubdivScheme::Catmark, 2, {}}));
  const AovLayout layout({"diffuse", "specular", "lights"}, {key});
  RenderOptions o;
  o.samples = 2;
  const Image image = render_image(scene, layout, o);
  const int d = layout.offset(AovKind::Diffuse), s = layout.offset(AovKind::Specular),
            k = layout.offset(AovKind::Light, 0);
  EXPECT_EQ(layout.channel_names()[std::size_t(k)], "key.R");
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 12; ++x) {
      const float* p = image.pixel(x, y);
      EXPECT_NEAR(p[d] + p[s], p[0], 1e-5f * (1 + p[0]));
      EXPECT_NEAR(p[k], p[0], 1e-5f * (1 + p[0]));  // one light: it has all of the beauty
    }
}

TEST(EmbreeScene, PacketsFindExactlyTheSingleRayHits) {
  // Camera rays over a sphere of 8k triangles, about half hitting: packets (rtcIntersect8,
  // rtcOccluded8) must give the bits rtcIntersect1 and the answers rtcOccluded1 give, whatever
  // packet a ray falls in, or a tiled render would differ from a whole one.
  const MeshShading shading(test::uv_sphere(1, 64, 64), "sphere");
  const EmbreeScene embree({&shading});
  const Camera camera = look_at({0.3, 0.2, 3}, {0, 0, 0}, {0, 1, 0}, 50, 97, 61);
  const Eigen::Matrix3f world_from_pixel =
      (camera.R.transpose() * camera.K.inverse()).cast<float>();
  std::vector<Ray> rays;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x)
      rays.push_back({camera.centre().cast<float>(),
                      (world_from_pixel * Eigen::Vector3f(x + 0.5f, y + 0.5f, 1)).normalized(), 0,
                      std::numeric_limits<float>::infinity()});
  int hits = 0;
  for (int offset : {0, 1, 37}) {
    const int n = int(rays.size()) - offset;
    std::vector<std::optional<Hit>> streamed(static_cast<std::size_t>(n));
    embree.intersect_coherent(rays.data() + offset, streamed.data(), n);
    for (int i = 0; i < n; ++i) {
      const std::optional<Hit> single = embree.intersect(rays[std::size_t(offset + i)]);
      ASSERT_EQ(single.has_value(), streamed[std::size_t(i)].has_value()) << i;
      if (!single) continue;
      const Hit& h = *streamed[std::size_t(i)];
      EXPECT_EQ(single->triangle, h.triangle);
      EXPECT_EQ(std::memcmp(&single->t, &h.t, sizeof(float)), 0);
      EXPECT_EQ(std::memcmp(&single->u, &h.u, sizeof(float)), 0);
      EXPECT_EQ(std::memcmp(&single->v, &h.v, sizeof(float)), 0);
      hits += offset == 0;
    }
  }
  EXPECT_GT(hits, int(rays.size()) / 4);
  EXPECT_LT(hits, int(rays.size()));

  // Shadow rays from the hit points (and from the camera for misses) toward a light beside the
  // sphere: some blocked, some not; every fifth ray empty (t_max < t_min), which finds nothing.
  std::vector<Ray> shadows;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const std::optional<Hit> hit = embree.intersect(rays[i]);
    const Eigen::Vector3f p = rays[i].origin + (hit ? 0.999f * hit->t : 1.0f) * rays[i].direction;
    shadows.push_back({p, Eigen::Vector3f(0.8f, 0.3f, -0.5f).normalized(), 0,
                       i % 5 == 4 ? -1.0f : std::numeric_limits<float>::infinity()});
  }
  int blocked = 0;
  for (int offset : {0, 3}) {
    const int n = int(shadows.size()) - offset;
    std::unique_ptr<bool[]> packed(new bool[std::size_t(n)]);
    embree.occluded_coherent(shadows.data() + offset, packed.get(), n);
    for (int i = 0; i < n; ++i) {
      const Ray& r = shadows[std::size_t(offset + i)];
      ASSERT_EQ(embree.occluded(r), packed[std::size_t(i)]) << i;
      if (r.t_max < r.t_min) {
        EXPECT_FALSE(packed[std::size_t(i)]);
      }
      blocked += offset == 0 && packed[std::size_t(i)];
    }
  }
  EXPECT_GT(blocked, int(shadows.size()) / 10);
  EXPECT_LT(blocked, int(shadows.size()) * 4 / 5);
}

TEST(Subsurface, AlbedoInversionAndLosslessWalk) {
  // α(0) = 0, α(1) = 1, increasing in between.
  const Rgb a = single_scattering_albedo({0.0f, 0.5f, 1.0f});
  EXPECT_NEAR(a[0], 0, 1e-5);
  EXPECT_NEAR(a[2], 1, 1e-5);
  EXPECT_GT(a[1], 0.5f);  // multiple scattering darkens: α must exceed A
  // A walk with α = 1 inside a closed surface always comes out, with its throughput intact.
  Mesh cube = test::cube_mesh(1);
  MeshShading shading(cube, "cube");
  const EmbreeScene embree({&shading});
  int exits = 0;
  for (int i = 0; i < 200; ++i) {
    SampleStream random(0, i, 0, 0);
    Eigen::Vector3f direction = uniform_sphere(random.next2());
    Rgb throughput = Rgb::Ones();
    if (subsurface_walk(embree, Eigen::Vector3f::Zero(), direction, Rgb::Constant(4), Rgb::Ones(),
                        random, throughput))
      ++exits;
    EXPECT_EQ(throughput[0], 1.0f);
  }
  EXPECT_EQ(exits, 200);
}

TEST(Subsurface, ChromaticWalkGivesEachChannelItsOwnMediumsWalk) {
  // One walk for three extinctions (spectral MIS) must give each channel what a walk in that
  // channel's medium alone gives (the grey walk, a second estimator): the same expected exit
  // throughput, and the same expected exit distance from the entry (× throughput). Walks enter
  // a cube's top face straight down.
  Mesh cube = test::cube_mesh(1);
  MeshShading shading(cube, "cube");
  const EmbreeScene embree({&shading});
  const Rgb sigma_t(1.0f, 2.5f, 6.0f), alpha(0.95f, 0.8f, 0.6f);
  const Eigen::Vector3f entry(0, 0, 1 - 1e-4f);
  constexpr int kWalks = 20000;
  const auto walks = [&](const Rgb& s, const Rgb& a, int seed, int channel) {
    std::vector<double> weight, reach;  // throughput; throughput × distance of the exit
    for (int i = 0; i < kWalks; ++i) {
      SampleStream random(seed, i, 0, 0);
      Eigen::Vector3f direction = -Eigen::Vector3f::UnitZ();
      Rgb throughput = Rgb::Ones();
      const std::optional<Hit> exit =
          subsurface_walk(embree, entry, direction, s, a, random, throughput);
      const double w = exit ? throughput[channel] : 0;
      const Eigen::Vector3f p =
          exit ? shading.evaluate(exit->triangle, exit->barycentric()).position.cast<float>()
               : entry;
      weight.push_back(w);
      reach.push_back(w * (p - entry).norm());
    }
    return std::pair{stats(weight), stats(reach)};
  };
  double reach[3];
  for (int c = 0; c < 3; ++c) {
    const auto [w, d] = walks(sigma_t, alpha, 0, c);
    const auto [w1, d1] = walks(Rgb::Constant(sigma_t[c]), Rgb::Constant(alpha[c]), c + 1, 0);
    std::printf(
        "channel %d: throughput %.4f ± %.4f (own medium %.4f ± %.4f), reach %.4f ± "
        "%.4f (%.4f ± %.4f)\n",
        c, w.mean, w.error(), w1.mean, w1.error(), d.mean, d.error(), d1.mean, d1.error());
    EXPECT_NEAR(w.mean, w1.mean, 4 * std::hypot(w.error(), w1.error())) << c;
    EXPECT_NEAR(d.mean, d1.mean, 4 * std::hypot(d.error(), d1.error())) << c;
    reach[c] = d.mean / w.mean;
  }
  EXPECT_GT(reach[0], 2 * reach[2]);  // red comes out further from where it went in than blue

  // The whole path's balance heuristic bounds every channel's weight by 3 α_k^n ≤ 3, however
  // many times the walk scattered.
  float largest = 0;
  for (int i = 0; i < kWalks; ++i) {
    SampleStream random(7, i, 0, 0);
    Eigen::Vector3f direction = -Eigen::Vector3f::UnitZ();
    Rgb throughput = Rgb::Ones();
    if (subsurface_walk(embree, entry, direction, sigma_t, Rgb::Ones(), random, throughput))
      largest = std::max(largest, throughput.maxCoeff());
  }
  EXPECT_LE(largest, 3.0f + 1e-4f);
  EXPECT_GT(largest, 1.5f);  // and the bound is approached: the weights do vary
}

}  // namespace
}  // namespace crease::renderer
