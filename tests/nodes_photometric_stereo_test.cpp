// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "evaluation/angular_error.h"
#include "evaluation/lambertian.h"
#include "nodes/error.h"
#include "nodes/image/image.h"
#include "nodes/normals/photometric_stereo.h"
#include "tests/expect_error.h"

namespace crease {
namespace {

constexpr int kSize = 96;
const Rect kFrame = Rect::from_size(kSize, kSize);

/// n lights on a Fibonacci spiral over the cap within 50° of the view direction: the spread of a
/// light stage or of DiLiGenT's grid.
std::vector<PhotometricLight> spiral_lights(int n) {
  std::vector<PhotometricLight> lights;
  const double cap = 1 - std::cos(50 * std::numbers::pi / 180);
  for (int i = 0; i < n; ++i) {
    double z = 1 - cap * (i + 0.5) / n;
    double r = std::sqrt(1 - z * z), phi = 2.399963229728653 * i;  // golden angle
    PhotometricLight l;
    l.direction = Eigen::Vector3f(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
    lights.push_back(l);
  }
  return lights;
}

/// A hemisphere filling most of the frame: N = ((u, v, sqrt(1 − u² − v²)), with u right and v up
/// in units of the radius, so the normals cover every tilt up to `max_tilt_deg`.
Image sphere_normals(double max_tilt_deg = 75) {
  Image n(kFrame, 4);
  const double c = kSize / 2.0, radius = kSize * 0.47;
  const double max_r = std::sin(max_tilt_deg * std::numbers::pi / 180);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      double u = (x + 0.5 - c) / radius, v = -(y + 0.5 - c) / radius;
      double r2 = u * u + v * v;
      if (r2 > max_r * max_r) continue;
      float* p = n.pixel(x, y);
      p[0] = float(u);
      p[1] = float(v);
      p[2] = float(std::sqrt(1 - r2));
      p[3] = 1;
    }
  return n;
}

/// Normals of the height field h = a sin(2πu/λ) cos(2πv/μ) (u right, v up, in pixels):
/// N ∝ (−∂h/∂u, −∂h/∂v, 1), wrinkles of up to ~40° slope.
Image wrinkle_normals() {
  Image n(kFrame, 4);
  const double a = 3.0, k1 = 2 * std::numbers::pi / 23, k2 = 2 * std::numbers::pi / 17;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      double u = x + 0.5, v = -(y + 0.5);
      Eigen::Vector3d g(-a * k1 * std::cos(k1 * u) * std::cos(k2 * v),
                        a * k2 * std::sin(k1 * u) * std::sin(k2 * v), 1);
      g.normalize();
      float* p = n.pixel(x, y);
      for (int c = 0; c < 3; ++c) p[c] = float(g[c]);
      p[3] = 1;
    }
  return n;
}

/// A smoothly varying RGB albedo, so a per-pixel fit cannot pass by assuming a constant.
Image varying_albedo() {
  Image a(kFrame, 3);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      float* p = a.pixel(x, y);
      p[0] = 0.6f + 0.3f * float(std::sin(x * 0.11));
      p[1] = 0.5f + 0.2f * float(std::cos(y * 0.07));
      p[2] = 0.3f + 0.1f * float(std::sin((x + y) * 0.05));
    }
  return a;
}

struct Shading {
  float specular = 0;      ///< Blinn-Phong weight on the lights it is applied to
  float exponent = 40;     ///< Blinn-Phong exponent
  int specular_every = 1;  ///< specular on lights 0, every, 2·every, ...
  float shadow_floor = 0;  ///< value of an attached shadow, as a fraction of the albedo
};

/// I_c = e_c (ρ_c max(0, N·L) + k_s max(0, N·H)^p) with H the half vector of L and the view
/// (0, 0, 1): the Lambertian model plus, optionally, Blinn-Phong highlights, and attached shadows
/// that are dim (interreflected light) rather than black.
std::vector<Image> render(const Image& normals, const Image& albedo,
                          const std::vector<PhotometricLight>& lights, const Shading& s = {}) {
  std::vector<Image> images;
  for (std::size_t k = 0; k < lights.size(); ++k) {
    Image im(kFrame, 3);
    Eigen::Vector3d l = lights[k].direction.cast<double>().normalized();
    Eigen::Vector3d h = (l + Eigen::Vector3d(0, 0, 1)).normalized();
    bool shiny = s.specular > 0 && k % std::size_t(s.specular_every) == 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const float* n = normals.pixel(x, y);
        if (n[3] < 0.5f) continue;
        Eigen::Vector3d nd(n[0], n[1], n[2]);
        double shade = nd.dot(l);
        double spec =
            shiny && shade > 0 ? s.specular * std::pow(std::max(0.0, nd.dot(h)), s.exponent) : 0.0;
        for (int c = 0; c < 3; ++c) {
          double rho = albedo.at(x, y, c);
          double diffuse = shade > 0 ? rho * shade : s.shadow_floor * rho;
          im.at(x, y, c) = float(lights[k].intensity[c] * (diffuse + spec));
        }
      }
    images.push_back(std::move(im));
  }
  return images;
}

std::vector<ConstImageView> views(const std::vector<Image>& images) {
  return {images.begin(), images.end()};
}

struct Result {
  Image normals{kFrame, 4};
  Image albedo{kFrame, 3};
};

Result solve(const std::vector<Image>& images, const std::vector<PhotometricLight>& lights,
             const PhotometricStereoOptions& options = {}, const ConstImageView& mask = {}) {
  Result r;
  auto v = views(images);
  photometric_stereo(r.normals, r.albedo, v, lights, mask, kFrame, options);
  return r;
}

/// Valid pixels of `estimate` among those valid in `truth`.
double coverage(const Image& estimate, const Image& truth) {
  double valid = 0, total = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (truth.at(x, y, 3) > 0.5f) {
        ++total;
        valid += estimate.at(x, y, 3) > 0.5f;
      }
  return valid / total;
}

/// Largest relative error of the recovered albedo over the pixels valid in `normals`.
double albedo_error(const Result& r, const Image& truth) {
  double worst = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (r.normals.at(x, y, 3) > 0.5f)
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(double(r.albedo.at(x, y, c)) / truth.at(x, y, c) - 1));
  return worst;
}

bool same_bits(const Image& a, const Image& b) {
  return a.bounds() == b.bounds() && a.channels() == b.channels() &&
         std::memcmp(a.data(), b.data(), std::size_t(a.bounds().area()) * a.channels() * 4) == 0;
}

TEST(PhotometricStereo, NoiselessGreySphereIsExact) {
  Image truth = sphere_normals();
  auto lights = spiral_lights(12);
  std::vector<Image> images;
  for (const auto& l : lights) {
    Image im(kFrame, 1);
    render_lambertian(im, truth, kFrame, {.light = l.direction, .albedo = 0.8f});
    images.push_back(std::move(im));
  }
  for (const auto& options :
       {PhotometricStereoOptions::least_squares(), PhotometricStereoOptions{}}) {
    Result r = solve(images, lights, options);
    AngularErrorStats e = angular_error(r.normals, truth, kFrame);
    EXPECT_LT(e.mean_deg, 0.1);
    EXPECT_LT(e.max_deg, 0.1);
    EXPECT_GT(coverage(r.normals, truth), 0.99);
    // A grey stack gives a grey albedo.
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x)
        if (r.normals.at(x, y, 3) > 0.5f) {
          ASSERT_NEAR(r.albedo.at(x, y, 0), 0.8f, 1e-4f);
          ASSERT_EQ(r.albedo.at(x, y, 0), r.albedo.at(x, y, 2));
        } else {
          ASSERT_EQ(r.normals.at(x, y, 0), 0.0f);
          ASSERT_EQ(r.albedo.at(x, y, 1), 0.0f);
        }
  }
}

TEST(PhotometricStereo, NoiselessWrinklesAndAlbedoAreRecovered) {
  Image truth = wrinkle_normals(), rho = varying_albedo();
  auto lights = spiral_lights(8);
  auto images = render(truth, rho, lights);
  for (const auto& options :
       {PhotometricStereoOptions::least_squares(), PhotometricStereoOptions{}}) {
    Result r = solve(images, lights, options);
    AngularErrorStats e = angular_error(r.normals, truth, kFrame);
    EXPECT_LT(e.mean_deg, 0.1);
    EXPECT_LT(e.max_deg, 0.1);
    EXPECT_EQ(e.pixels, kFrame.area());
    EXPECT_LT(albedo_error(r, rho), 1e-4);
  }
}

TEST(PhotometricStereo, RejectionKeepsHighlightsAndShadowsOut) {
  Image truth = sphere_normals(70), rho = varying_albedo();
  auto lights = spiral_lights(24);
  // Highlights (Blinn-Phong, exponent 100) on every other light; attached shadows at 3% of the
  // albedo (interreflected light), which plain least squares takes for shading.
  auto images =
      render(truth, rho, lights,
             {.specular = 0.8f, .exponent = 100, .specular_every = 2, .shadow_floor = 0.03f});
  Result plain = solve(images, lights, PhotometricStereoOptions::least_squares());
  Result robust = solve(images, lights);
  AngularErrorStats ep = angular_error(plain.normals, truth, kFrame);
  AngularErrorStats er = angular_error(robust.normals, truth, kFrame);
  EXPECT_GT(ep.mean_deg, 2.0);
  EXPECT_GT(ep.max_deg, 10.0);
  EXPECT_LT(er.mean_deg, 0.1);
  EXPECT_LT(er.median_deg, 0.01);
  EXPECT_LT(er.max_deg, 5.0);
  EXPECT_GT(coverage(robust.normals, truth), 0.99);
  EXPECT_LT(albedo_error(robust, rho), 0.05);
  EXPECT_GT(albedo_error(plain, rho), 0.1);
}

TEST(PhotometricStereo, RejectionCostsLittleOnCleanNoisyPhotos) {
  // Tilts up to 35° under lights within 50° of the view: every light is lit everywhere, so plain
  // least squares is the best linear estimate and the robust fit can only lose efficiency.
  Image truth = sphere_normals(35), rho = varying_albedo();
  auto lights = spiral_lights(24);
  auto images = render(truth, rho, lights);
  std::mt19937 random(7);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  for (Image& im : images)
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x)
        for (int c = 0; c < 3; ++c)
          if (truth.at(x, y, 3) > 0.5f) im.at(x, y, c) += noise(random);
  AngularErrorStats ep = angular_error(
      solve(images, lights, PhotometricStereoOptions::least_squares()).normals, truth, kFrame);
  AngularErrorStats er = angular_error(solve(images, lights).normals, truth, kFrame);
  EXPECT_GT(ep.mean_deg, 0.1);  // the noise is visible
  EXPECT_LT(er.mean_deg, 1.15 * ep.mean_deg);
}

TEST(PhotometricStereo, IntensitiesDivideOutPerChannel) {
  Image truth = wrinkle_normals(), rho = varying_albedo();
  auto lights = spiral_lights(10);
  for (std::size_t k = 0; k < lights.size(); ++k)
    lights[k].intensity =
        Eigen::Vector3f(0.5f + 0.2f * float(k), 1.5f - 0.1f * float(k), k % 2 ? 2.0f : 0.7f);
  auto images = render(truth, rho, lights);
  Result r = solve(images, lights);
  EXPECT_LT(angular_error(r.normals, truth, kFrame).max_deg, 0.1);
  EXPECT_LT(albedo_error(r, rho), 1e-4);

  // The same photos taken to come from equal white lights: the fit is wrong.
  auto white = lights;
  for (auto& l : white) l.intensity = Eigen::Vector3f(1, 1, 1);
  Result wrong = solve(images, white, PhotometricStereoOptions::least_squares());
  EXPECT_GT(angular_error(wrong.normals, truth, kFrame).mean_deg, 2.0);

  // Every light twice as bright: the same normals, half the albedo.
  auto doubled = lights;
  for (auto& l : doubled) l.intensity *= 2;
  Result half = solve(images, doubled);
  EXPECT_LT(angular_error(half.normals, r.normals, kFrame).max_deg, 1e-3);
  EXPECT_NEAR(half.albedo.at(40, 50, 1), 0.5f * r.albedo.at(40, 50, 1), 1e-6f);
}

TEST(PhotometricStereo, NonUnitDirectionsAreNormalised) {
  Image truth = wrinkle_normals(), rho = varying_albedo();
  auto lights = spiral_lights(8);
  auto images = render(truth, rho, lights);
  auto scaled = lights;
  scaled[0].direction *= 4;
  scaled[5].direction *= 0.3f;
  Result a = solve(images, lights), b = solve(images, scaled);
  EXPECT_LT(angular_error(a.normals, b.normals, kFrame).max_deg, 1e-3);
  EXPECT_LT(angular_error(b.normals, truth, kFrame).max_deg, 0.1);
}

TEST(PhotometricStereo, TilesAndThreadCountsGiveTheSameBits) {
  Image truth = sphere_normals(70), rho = varying_albedo();
  auto lights = spiral_lights(16);
  auto images =
      render(truth, rho, lights, {.specular = 0.5f, .specular_every = 3, .shadow_floor = 0.02f});
  auto v = views(images);
  auto run = [&](int threads, bool tiled) {
    Result r;
    tbb::task_arena arena(threads);
    arena.execute([&] {
      if (!tiled) {
        photometric_stereo(r.normals, r.albedo, v, lights, {}, kFrame, {});
        return;
      }
      for (int y = 0; y < kSize; y += 37)
        for (int x = 0; x < kSize; x += 29)
          photometric_stereo(r.normals, r.albedo, v, lights, {},
                             intersect(kFrame, Rect{x, y, x + 29, y + 37}), {});
    });
    return r;
  };
  Result whole1 = run(1, false), whole2 = run(2, false), tiles2 = run(2, true);
  EXPECT_TRUE(same_bits(whole1.normals, whole2.normals));
  EXPECT_TRUE(same_bits(whole1.albedo, whole2.albedo));
  EXPECT_TRUE(same_bits(whole1.normals, tiles2.normals));
  EXPECT_TRUE(same_bits(whole1.albedo, tiles2.albedo));
}

TEST(PhotometricStereo, MaskedPixelsAreInvalidAndAlbedoIsOptional) {
  Image truth = wrinkle_normals(), rho = varying_albedo();
  auto lights = spiral_lights(8);
  auto images = render(truth, rho, lights);
  Image mask(kFrame, 1, 1.0f);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < 10; ++x) mask.at(x, y, 0) = 0;
  Image normals(kFrame, 4, 7.0f);
  auto v = views(images);
  photometric_stereo(normals, {}, v, lights, mask, kFrame, {});
  for (int c = 0; c < 4; ++c) EXPECT_EQ(normals.at(3, 20, c), 0.0f);
  EXPECT_EQ(normals.at(10, 20, 3), 1.0f);
  AngularErrorStats e = angular_error(normals, truth, kFrame);
  EXPECT_EQ(e.pixels, kFrame.area() - 10 * kSize);
  EXPECT_LT(e.max_deg, 0.1);
}

/// Three photos of a plane facing the camera, under lights that span three dimensions.
struct Plane {
  std::vector<PhotometricLight> lights;
  std::vector<Image> images;
};

Plane plane(std::vector<Eigen::Vector3f> directions) {
  Plane p;
  Image flat(kFrame, 4);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      flat.at(x, y, 2) = 1;
      flat.at(x, y, 3) = 1;
    }
  for (const auto& d : directions) {
    PhotometricLight l;
    l.direction = d;
    p.lights.push_back(l);
  }
  p.images = render(flat, Image(kFrame, 3, 0.5f), p.lights);
  return p;
}

TEST(PhotometricStereo, PixelsWithTooFewOrIllConditionedLightsAreInvalid) {
  const float s = std::sin(0.5f), c = std::cos(0.5f);
  // Lights 1-3 lie in the xz plane: without light 4 no normal can be solved.
  Plane p = plane({{0, 0, 1}, {s, 0, c}, {-s, 0, c}, {0, s, c}});
  p.images[3].at(5, 5, 0) = p.images[3].at(5, 5, 1) = p.images[3].at(5, 5, 2) = 0;  // shadow
  p.images[1].at(6, 6, 1) = std::numeric_limits<float>::quiet_NaN();
  p.images[2].at(6, 6, 0) = std::numeric_limits<float>::infinity();
  auto options = PhotometricStereoOptions::least_squares();
  Result r = solve(p.images, p.lights, options);
  EXPECT_EQ(r.normals.at(5, 5, 3), 0.0f);  // ill-conditioned
  EXPECT_EQ(r.normals.at(6, 6, 3), 0.0f);  // two non-finite samples: two lights left
  EXPECT_EQ(r.normals.at(7, 7, 3), 1.0f);
  EXPECT_NEAR(r.normals.at(7, 7, 2), 1.0f, 1e-6f);
  EXPECT_NEAR(r.albedo.at(7, 7, 0), 0.5f, 1e-6f);

  // A highlight clipped at the white level is rejected only when that level is given.
  p.images[0].at(8, 8, 0) = p.images[0].at(8, 8, 1) = p.images[0].at(8, 8, 2) = 0.45f;
  r = solve(p.images, p.lights, options);
  EXPECT_GT(r.normals.at(8, 8, 2), 0.9f);
  EXPECT_LT(r.normals.at(8, 8, 2), 0.999f);
  options.saturation_level = 0.45f;  // light 1 gives 0.5 (clipped to 0.45), the others 0.44
  r = solve(p.images, p.lights, options);
  EXPECT_NEAR(r.normals.at(8, 8, 2), 1.0f, 1e-6f);
  EXPECT_NEAR(r.albedo.at(8, 8, 2), 0.5f, 1e-6f);
}

using test::expect_bad_input;

TEST(PhotometricStereo, BadInputNamesThePhotoOrLight) {
  const float s = std::sin(0.5f), c = std::cos(0.5f);
  Plane p = plane({{0, 0, 1}, {s, 0, c}, {-s, 0, c}, {0, s, c}});
  auto run = [&](std::vector<ConstImageView> v, std::vector<PhotometricLight> l,
                 PhotometricStereoOptions o = {}) {
    Result r;
    photometric_stereo(r.normals, r.albedo, v, l, {}, kFrame, o);
  };
  auto v = views(p.images);
  const auto& l = p.lights;

  expect_bad_input([&] { run({v[0], v[1]}, {l[0], l[1]}); }, "at least 3 photos, got 2");
  expect_bad_input([&] { run(v, {l[0], l[1], l[2]}); }, "4 photos but 3 lights");

  Image small(Rect::from_size(kSize, kSize - 1), 3);
  expect_bad_input([&] { run({v[0], v[1], small, v[3]}, l); }, "photo 3 covers");
  Image grey(kFrame, 1);
  expect_bad_input([&] { run({v[0], grey, v[2], v[3]}, l); }, "photo 2 has 1 channel(s)");
  Image two(kFrame, 2);
  expect_bad_input([&] { run({two, two, two, two}, l); }, "photo 1 has 2 channels");

  auto zero = l;
  zero[1].direction = Eigen::Vector3f::Zero();
  expect_bad_input([&] { run(v, zero); }, "light 2 has a zero direction");
  auto nan = l;
  nan[3].direction.y() = std::numeric_limits<float>::quiet_NaN();
  expect_bad_input([&] { run(v, nan); }, "light 4 has a direction that is not finite");
  auto dark = l;
  dark[2].intensity = Eigen::Vector3f(1, 0, 1);
  expect_bad_input([&] { run(v, dark); }, "light 3 has intensity");
  auto flat = l;
  flat[3].direction = Eigen::Vector3f(0.3f, 0, 1);
  expect_bad_input([&] { run(v, flat); }, "do not span three dimensions");

  PhotometricStereoOptions few;
  few.min_inliers = 2;
  expect_bad_input([&] { run(v, l, few); }, "min_inliers");
  PhotometricStereoOptions greedy;
  greedy.dark_fraction = 0.6f;
  greedy.bright_fraction = 0.4f;
  expect_bad_input([&] { run(v, l, greedy); }, "dark_fraction");

  PhotometricStereoOptions nan_level;
  nan_level.shadow_level = std::numeric_limits<float>::quiet_NaN();
  expect_bad_input([&] { run(v, l, nan_level); }, "shadow_level");
  Image small_mask(Rect::from_size(kSize / 2, kSize), 1, 1.0f);
  expect_bad_input(
      [&] {
        Result r;
        photometric_stereo(r.normals, r.albedo, v, l, small_mask, kFrame, {});
      },
      "the mask covers");

  // An output that does not cover the region is the caller's bug, not the user's.
  Image normals(Rect::from_size(8, 8), 4);
  try {
    photometric_stereo(normals, {}, v, l, {}, kFrame, {});
    ADD_FAILURE() << "no error for an output that does not cover the region";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Processing);
  }
}

}  // namespace
}  // namespace crease
