// SPDX-License-Identifier: Apache-2.0
// Shading-based refinement against a prior depth, on analytic surfaces seen by a perspective
// camera: a sphere with a Gaussian bump photographed under one light, refined from the sphere
// without it (in place, and shifted by a few pixels); and an albedo step on the plain sphere,
// which must not be read as shape. Truth normals come from the surfaces' analytic derivatives,
// not from the refinement's finite differences.
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "evaluation/angular_error.h"
#include "nodes/error.h"
#include "nodes/image/image.h"
#include "nodes/normals/prior_refinement.h"

namespace crease {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr int kSize = 160;
constexpr double kFocal = 800, kCentre = 80;
constexpr double kDistance = 1000, kRadius = 80;  // world units: the sphere's 64 pixels radius

Eigen::Matrix3d camera_matrix() {
  Eigen::Matrix3d k;
  k << kFocal, 0, kCentre, 0, kFocal, kCentre, 0, 0, 1;
  return k;
}

/// A surface as camera z over continuous pixel positions (x right, y down), with its
/// analytic derivatives; nullopt off the surface.
struct DepthSample {
  double z, zx, zy;
};
using Surface = std::function<std::optional<DepthSample>(double, double)>;

/// The near side of a sphere of kRadius about (cx, 0, kDistance) (camera frame), by implicit
/// differentiation of |Z u − C|² = R², u = K⁻¹ (x, y, 1).
Surface sphere(double shift_pixels = 0) {
  const Vec3 c(shift_pixels * kDistance / kFocal, 0, kDistance);
  return [c](double x, double y) -> std::optional<DepthSample> {
    const Vec3 u((x - kCentre) / kFocal, (y - kCentre) / kFocal, 1);
    const double uu = u.squaredNorm(), uc = u.dot(c), k = c.squaredNorm() - kRadius * kRadius;
    const double disc = uc * uc - uu * k;
    if (disc <= 0) return std::nullopt;
    const double z = (uc - std::sqrt(disc)) / uu;
    const double fz = 2 * z * uu - 2 * uc;
    const double fx = z * z * 2 * u.x() / kFocal - 2 * z * c.x() / kFocal;
    const double fy = z * z * 2 * u.y() / kFocal - 2 * z * c.y() / kFocal;
    return DepthSample{z, -fx / fz, -fy / fz};
  };
}

/// `base` with a Gaussian bump of `height` (world units, toward the camera) and σ `sigma`
/// pixels at pixel (bx, by).
Surface bumped(Surface base, double height, double sigma, double bx, double by) {
  return [=](double x, double y) -> std::optional<DepthSample> {
    std::optional<DepthSample> s = base(x, y);
    if (!s) return s;
    const double dx = x - bx, dy = y - by;
    const double b = height * std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
    s->z -= b;
    s->zx += b * dx / (sigma * sigma);
    s->zy += b * dy / (sigma * sigma);
    return s;
  };
}

/// The unit normal of P = Z u, as an image vector (x right, y up, z toward the camera).
Vec3 normal_at(const DepthSample& s, double x, double y) {
  const Vec3 u((x - kCentre) / kFocal, (y - kCentre) / kFocal, 1);
  const Vec3 px = s.zx * u + s.z * Vec3(1 / kFocal, 0, 0);
  const Vec3 py = s.zy * u + s.z * Vec3(0, 1 / kFocal, 0);
  const Vec3 m = py.cross(px).normalized();  // toward the camera: −z in the camera frame
  return {m.x(), -m.y(), -m.z()};
}

struct Views {
  Image normals{Rect::from_size(kSize, kSize), 4, 0.0f};
  Image depth{Rect::from_size(kSize, kSize), 1, std::numeric_limits<float>::quiet_NaN()};
};

/// Normals and depth at the pixel centres within `disc` pixels of the image centre.
Views view_of(const Surface& s, double disc) {
  Views v;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      if (std::hypot(px - kCentre, py - kCentre) > disc) continue;
      const std::optional<DepthSample> d = s(px, py);
      if (!d) continue;
      const Vec3 n = normal_at(*d, px, py);
      float* p = v.normals.pixel(x, y);
      p[0] = float(n.x());
      p[1] = float(n.y());
      p[2] = float(n.z());
      p[3] = 1;
      v.depth.at(x, y, 0) = float(d->z);
    }
  return v;
}

const Vec3 kLight = Vec3(0.35, 0.45, 0.82).normalized();  // about 35° from the view

/// I = ambient + ρ max(0, N·S), ρ from `albedo` per pixel.
Image photo(const Image& normals, const std::function<double(int, int)>& albedo,
            double ambient = 0.02) {
  Image i(normals.bounds(), 1, 0.0f);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const float* n = normals.pixel(x, y);
      if (n[3] < 0.5f) continue;
      const double s = std::max(0.0, Vec3(n[0], n[1], n[2]).dot(kLight));
      i.at(x, y, 0) = float(ambient + albedo(x, y) * s);
    }
  return i;
}

/// Pixels within `radius` of (cx, cy).
Image disc_mask(double cx, double cy, double radius) {
  Image m(Rect::from_size(kSize, kSize), 1, 0.0f);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= radius) m.at(x, y, 0) = 1;
  return m;
}

Image refine(const Image& intensity, const Image& prior_depth, const Image& mask,
             PriorRefinementOptions o = {}) {
  o.light = kLight;
  if (getenv("DBG"))
    o.progress = [](const PriorRefinementProgress& p) {
      std::printf("it %d E %.6g rms %.4g\n", p.iteration, p.energy, p.brightness_rms);
    };
  if (getenv("SIG")) o.albedo_sigma = atof(getenv("SIG"));
  if (getenv("ROB")) o.robust_scale = atof(getenv("ROB"));
  if (getenv("PRI")) o.prior = atof(getenv("PRI"));
  if (getenv("RNG")) o.albedo_range = atof(getenv("RNG"));
  if (getenv("TAU")) o.prior_scale = atof(getenv("TAU"));
  if (getenv("SMO")) o.smoothness = atof(getenv("SMO"));
  if (getenv("ITS")) o.iterations = atoi(getenv("ITS"));
  o.ambient = 0.02;
  o.albedo = 0.7;
  Image out(intensity.bounds(), 4);
  refine_against_prior(out, {}, intensity, prior_depth, mask, intensity.bounds(), camera_matrix(),
                       o);
  return out;
}

constexpr double kBumpX = 95, kBumpY = 70, kBumpSigma = 5, kBumpHeight = 1.5;
constexpr double kDomain = 56;  // pixels: the refinement's domain inside the sphere's outline

TEST(PriorRefinement, RecoversABumpTheCoarsePriorLacks) {
  // The prior is the sphere alone: its normals miss the bump by up to ~10°. Refined, the bump's
  // normals come back within a fifth of that error.
  const Views truth = view_of(bumped(sphere(), kBumpHeight, kBumpSigma, kBumpX, kBumpY), kDomain);
  const Views prior = view_of(sphere(), kDomain);
  const Image i = photo(truth.normals, [](int, int) { return 0.7; });
  const Image refined = refine(i, prior.depth, {});
  const Image bump = disc_mask(kBumpX, kBumpY, 2 * kBumpSigma);
  const AngularErrorStats before = angular_error(prior.normals, truth.normals, bump.bounds(), bump);
  const AngularErrorStats after = angular_error(refined, truth.normals, bump.bounds(), bump);
  const AngularErrorStats all = angular_error(refined, truth.normals, bump.bounds());
  std::printf("bump: prior %.2f° mean (%.2f° max), refined %.2f° (%.2f° max); whole domain %.2f°\n",
              before.mean_deg, before.max_deg, after.mean_deg, after.max_deg, all.mean_deg);
  EXPECT_GT(before.mean_deg, 3.0);  // the bump is there to be found
  EXPECT_LT(after.mean_deg, 0.2 * before.mean_deg);
  EXPECT_LT(all.mean_deg, 0.5);
}

/// Mean |(a − b) − (c − d)| over `mask`'s pixels, normals' RGB: the error of a difference map
/// a − b against the true c − d, in radians for small angles.
double difference_error(const Image& a, const Image& b, const Image& c, const Image& d,
                        const Image& mask) {
  double sum = 0;
  int n = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      if (mask.at(x, y, 0) < 0.5f) continue;
      Vec3 e = Vec3::Zero();
      for (int k = 0; k < 3; ++k)
        e[k] = (a.at(x, y, k) - b.at(x, y, k)) - (c.at(x, y, k) - d.at(x, y, k));
      sum += e.norm();
      ++n;
    }
  return sum / n;
}

TEST(PriorRefinement, RecoversTheBumpFromAPriorShiftedByThreePixels) {
  // The prior sphere 3 pixels off (its normals ~3° off everywhere, a low frequency the prior
  // term keeps): the detail, the difference between the refinements of the photos with and
  // without the bump (as the method's difference maps take it), is still the bump's.
  const Surface with_bump = bumped(sphere(), kBumpHeight, kBumpSigma, kBumpX, kBumpY);
  const Views truth = view_of(with_bump, kDomain), plain = view_of(sphere(), kDomain);
  const Views prior = view_of(sphere(3), kDomain);
  const auto grey = [](int, int) { return 0.7; };
  const Image refined = refine(photo(truth.normals, grey), prior.depth, {});
  const Image refined_plain = refine(photo(plain.normals, grey), prior.depth, {});
  const Image bump = disc_mask(kBumpX, kBumpY, 2 * kBumpSigma);
  const Image zero(bump.bounds(), 4, 0.0f);
  const double none = difference_error(zero, zero, truth.normals, plain.normals, bump);
  const double error = difference_error(refined, refined_plain, truth.normals, plain.normals, bump);
  std::printf("shifted prior: the bump's detail %.2f° without refinement, %.2f° refined\n",
              none * 180 / M_PI, error * 180 / M_PI);
  EXPECT_LT(error, 0.2 * none);
}

TEST(PriorRefinement, AnAlbedoStepIsNotReadAsShape) {
  // The plain sphere, the prior exact, albedo 0.5 left of the centre and 0.8 right of it: a
  // model with one albedo would read the 60% step as a crease tens of degrees deep. The
  // windowed albedo follows the step; the normals beside it stay within a degree or two.
  const Views truth = view_of(sphere(), kDomain);
  const Image i = photo(truth.normals, [](int x, int) { return x < int(kCentre) ? 0.5 : 0.8; });
  const Image refined = refine(i, truth.depth, {});
  Image band(Rect::from_size(kSize, kSize), 1, 0.0f);
  for (int y = 0; y < kSize; ++y)
    for (int x = int(kCentre) - 6; x < int(kCentre) + 6; ++x) band.at(x, y, 0) = 1;
  const AngularErrorStats step = angular_error(refined, truth.normals, band.bounds(), band);
  const AngularErrorStats all = angular_error(refined, truth.normals, band.bounds());
  std::printf("albedo step: %.2f° mean, %.2f° max within 6 px of it; whole domain %.2f°\n",
              step.mean_deg, step.max_deg, all.mean_deg);
  EXPECT_LT(step.mean_deg, 1.0);
  EXPECT_LT(step.max_deg, 4.0);
}

TEST(PriorRefinement, TheExactSurfaceIsAFixedPoint) {
  // Started from the truth with the photo it explains, the refinement stays there: the
  // objective's minimum is the surface (up to the forward differences' error).
  const Views truth = view_of(bumped(sphere(), kBumpHeight, kBumpSigma, kBumpX, kBumpY), kDomain);
  const Image i = photo(truth.normals, [](int, int) { return 0.7; });
  const Image refined = refine(i, truth.depth, {});
  const AngularErrorStats e = angular_error(refined, truth.normals, refined.bounds());
  EXPECT_LT(e.mean_deg, 0.3);
}

TEST(PriorRefinement, ResultsDoNotDependOnTheThreadCount) {
  const Views truth = view_of(bumped(sphere(), kBumpHeight, kBumpSigma, kBumpX, kBumpY), kDomain);
  const Views prior = view_of(sphere(), kDomain);
  const Image i = photo(truth.normals, [](int, int) { return 0.7; });
  PriorRefinementOptions o;
  o.iterations = 3;
  const Image two = refine(i, prior.depth, {}, o);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const Image single = refine(i, prior.depth, {}, o);
  EXPECT_EQ(std::memcmp(two.data(), single.data(), two.size() * sizeof(float)), 0);
}

TEST(PriorRefinement, BadOptionsAndAnEmptyDomainAreBadInput) {
  const Views prior = view_of(sphere(), kDomain);
  const Image i = photo(prior.normals, [](int, int) { return 0.7; });
  const auto kind = [&](PriorRefinementOptions o, const Image& mask) -> std::optional<ErrorKind> {
    try {
      refine(i, prior.depth, mask, o);
    } catch (const Error& e) {
      return e.kind();
    }
    return std::nullopt;
  };
  PriorRefinementOptions nan_prior;
  nan_prior.prior = std::nan("");
  EXPECT_EQ(kind(nan_prior, {}), ErrorKind::BadInput);
  PriorRefinementOptions wide;
  wide.albedo_sigma = 1e9;
  EXPECT_EQ(kind(wide, {}), ErrorKind::BadInput);
  EXPECT_EQ(kind({}, Image(i.bounds(), 1, 0.0f)), ErrorKind::BadInput);
}

}  // namespace
}  // namespace crease
