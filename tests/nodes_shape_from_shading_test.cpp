// SPDX-License-Identifier: Apache-2.0
// Single-light shape from shading and what it stands on: the image gradient, the intensity range
// and its calibration, light estimation from a silhouette, the bilateral filter of normals and
// normals from depth. Truth comes from analytic surfaces (sphere, planes, a sinusoidal wrinkle
// field, a crease) and hand-computed values.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "evaluation/angular_error.h"
#include "evaluation/depth_normals.h"
#include "evaluation/lambertian.h"
#include "nodes/error.h"
#include "nodes/image/copy_channels.h"
#include "nodes/image/gradient.h"
#include "nodes/image/gradient_stream.h"
#include "nodes/image/image.h"
#include "nodes/normals/bilateral_normals.h"
#include "nodes/normals/intensity_range.h"
#include "nodes/normals/light_direction.h"
#include "nodes/normals/light_estimation.h"
#include "nodes/normals/shape_from_shading.h"
#include "nodes/normals/shape_from_shading_formula.h"
#include "nodes/normals/silhouette_normals.h"
#include "tests/expect_error.h"

namespace crease {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double angle_deg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(double(a.normalized().dot(b.normalized())), -1.0, 1.0)) * kDeg;
}

Eigen::Vector3f normal_at(const Image& n, int x, int y) {
  return {n.at(x, y, 0), n.at(x, y, 1), n.at(x, y, 2)};
}

// A unit sphere of `radius` pixels centred in a size × size image, seen orthographically:
// N = (u, v, √(1 − u² − v²)) with u right and v up, in units of the radius.
struct Sphere {
  int size;
  double radius;
  double centre() const { return (size - 1) / 2.0; }
  double u(int x) const { return (x - centre()) / radius; }
  double v(int y) const { return (centre() - y) / radius; }
  double r(int x, int y) const { return std::hypot(u(x), v(y)); }
  Image normals() const {
    Image n(Rect::from_size(size, size), 4);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        double rr = u(x) * u(x) + v(y) * v(y);
        if (rr >= 1) continue;
        float* p = n.pixel(x, y);
        p[0] = float(u(x)), p[1] = float(v(y)), p[2] = float(std::sqrt(1 - rr)), p[3] = 1;
      }
    return n;
  }
  // Pixels with r below `fraction` of the radius.
  Image disk(double fraction) const {
    Image m(Rect::from_size(size, size), 1);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) m.at(x, y, 0) = r(x, y) < fraction ? 1.0f : 0.0f;
    return m;
  }
};

std::string fmt_light(const Eigen::Vector3f& s) {
  char text[64];
  std::snprintf(text, sizeof text, "light_%.2f_%.2f_%.2f_error_deg", s.x(), s.y(), s.z());
  return text;
}

Image alpha_mask(const Image& normals) {
  Image m(normals.bounds(), 1);
  for (int y = m.bounds().y0; y < m.bounds().y1; ++y)
    for (int x = m.bounds().x0; x < m.bounds().x1; ++x) m.at(x, y, 0) = normals.at(x, y, 3);
  return m;
}

Image render(const Image& normals, const Eigen::Vector3f& light, float albedo = 1,
             float ambient = 0) {
  Image image(normals.bounds(), 1);
  render_lambertian(image, normals, normals.bounds(), {light, albedo, ambient});
  return image;
}

Image sfs(const ConstImageView& intensity, const ConstImageView& mask,
          const ShapeFromShadingOptions& options) {
  Image normals(intensity.bounds(), 4);
  shape_from_shading(normals, intensity, mask, intensity.bounds(), options);
  return normals;
}

ShapeFromShadingOptions lit_by(const Eigen::Vector3f& light) {
  ShapeFromShadingOptions o;
  o.light = light;
  return o;
}

bool same_bits(const Image& a, const Image& b) {
  return a.bounds() == b.bounds() && a.channels() == b.channels() &&
         std::memcmp(a.data(), b.data(),
                     std::size_t(a.bounds().area()) * std::size_t(a.channels()) * sizeof(float)) ==
             0;
}

using test::error_kind_of;

const Eigen::Vector3f kFrontal{0, 0, 1};
const Eigen::Vector3f kOblique = Eigen::Vector3f(0.4f, 0.3f, 0.866f).normalized();

// ---------------------------------------------------------------------------------------------
// The image gradient

TEST(ImageGradient, RampHasItsSlopeInTheCameraFrameEverywhere) {
  // I = 3x − 2·row rises to the right and *up* (rows run down): camera gradient (3, 2).
  Image ramp(Rect{5, 7, 30, 25}, 1);
  for (int y = 7; y < 25; ++y)
    for (int x = 5; x < 30; ++x) ramp.at(x, y, 0) = 3.0f * x - 2.0f * y;
  for (float sigma : {0.0f, 1.5f}) {
    Image g(ramp.bounds(), 2);
    image_gradient(g, ramp, ramp.bounds(), {sigma});
    int r = image_gradient_footprint({sigma});
    for (int y = 7; y < 25; ++y)
      for (int x = 5; x < 30; ++x) {
        // Central differences are one-sided at the border, so exact there too; the Gaussian
        // replicates the edge, which bends a ramp within its footprint of the border.
        bool interior = ramp.bounds().padded(-r).contains(x, y);
        if (sigma > 0 && !interior) continue;
        EXPECT_NEAR(g.at(x, y, 0), 3.0f, 2e-4f) << sigma << " at " << x << "," << y;
        EXPECT_NEAR(g.at(x, y, 1), 2.0f, 2e-4f) << sigma << " at " << x << "," << y;
      }
  }
  EXPECT_EQ(image_gradient_footprint({}), 1);
  EXPECT_EQ(image_gradient_footprint({1.5f}), 5);
}

TEST(ImageGradient, TilesMatchTheWholeImageWhenGivenTheirFootprint) {
  Image src(Rect::from_size(61, 47), 1);
  std::mt19937 random(3);
  std::uniform_real_distribution<float> value(0, 1);
  for (int y = 0; y < 47; ++y)
    for (int x = 0; x < 61; ++x) src.at(x, y, 0) = value(random);
  for (float sigma : {0.0f, 2.0f}) {
    Image whole(src.bounds(), 2), tiled(src.bounds(), 2);
    image_gradient(whole, src, src.bounds(), {sigma});
    int r = image_gradient_footprint({sigma});
    for (int ty = 0; ty < 47; ty += 16)
      for (int tx = 0; tx < 61; tx += 20) {
        Rect tile = intersect({tx, ty, tx + 20, ty + 16}, src.bounds());
        ConstImageView part = ConstImageView(src).cropped(tile.padded(r));
        image_gradient(tiled, part, tile, {sigma});
      }
    EXPECT_TRUE(same_bits(whole, tiled)) << sigma;
  }
}

// nodes/image/gradient.h's definition evaluated directly, per pixel and in double: a second
// implementation for the streaming one, which works in float on strips of columns and bands of
// rows.
Eigen::Vector2d gradient_by_definition(const Image& src, int x, int y, float sigma) {
  const Rect& b = src.bounds();
  const auto at = [&](int u, int v) {
    return double(src.at(std::clamp(u, b.x0, b.x1 - 1), std::clamp(v, b.y0, b.y1 - 1), 0));
  };
  if (sigma == 0) {
    const int left = std::max(x - 1, b.x0), right = std::min(x + 1, b.x1 - 1);
    const int up = std::max(y - 1, b.y0), down = std::min(y + 1, b.y1 - 1);
    return {right > left ? (at(right, y) - at(left, y)) / (right - left) : 0.0,
            down > up ? (at(x, up) - at(x, down)) / (down - up) : 0.0};
  }
  const int r = image_gradient_footprint({sigma});
  std::vector<double> w;
  double sum = 0, moment = 0;
  for (int k = -r; k <= r; ++k) {
    w.push_back(std::exp(-0.5 * k * k / (double(sigma) * sigma)));
    sum += w.back();
    moment += double(k) * k * w.back();
  }
  Eigen::Vector2d g(0, 0);
  for (int i = -r; i <= r; ++i)
    for (int k = -r; k <= r; ++k) {
      const double wi = w[std::size_t(i + r)], wk = w[std::size_t(k + r)];
      g.x() += wi / sum * (k * wk / moment) * at(x + k, y + i);
      g.y() -= (i * wi / moment) * (wk / sum) * at(x + k, y + i);
    }
  return g;
}

TEST(ImageGradient, StripsAndBandsMatchTheDefinition) {
  // Wider than the engine's strips of columns, taller than its bands of rows, offset origin.
  for (float sigma : {0.0f, 1.0f, 2.5f}) {
    const int x1 = gradient_strip_width({sigma}, 1) + 37;
    Image src(Rect{-3, 5, x1, 150}, 1);
    std::mt19937 random(5);
    std::uniform_real_distribution<float> value(0, 1);
    for (int y = 5; y < 150; ++y)
      for (int x = -3; x < x1; ++x) src.at(x, y, 0) = value(random);
    Image g(src.bounds(), 2);
    image_gradient(g, src, src.bounds(), {sigma});
    double worst = 0;
    for (int y = 5; y < 150; ++y)
      for (int x = -3; x < x1; ++x) {
        const Eigen::Vector2d d = gradient_by_definition(src, x, y, sigma);
        worst = std::max({worst, std::abs(g.at(x, y, 0) - d.x()), std::abs(g.at(x, y, 1) - d.y())});
      }
    // Float sums of at most 15 x 15 products of values below 1.
    EXPECT_LT(worst, 2e-6) << "sigma " << sigma;
  }
}

TEST(ImageGradient, StridedViewsGiveTheSameBitsAsPackedOnes) {
  Image packed(Rect::from_size(700, 40), 1), interleaved(packed.bounds(), 3);
  std::mt19937 random(8);
  std::uniform_real_distribution<float> value(0, 1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 700; ++x)
      for (int c = 0; c < 3; ++c) interleaved.at(x, y, c) = value(random);
  copy_channels(packed, ConstImageView(interleaved).channel_range(1, 1), packed.bounds());
  for (float sigma : {0.0f, 1.5f}) {
    Image a(packed.bounds(), 2), wide(packed.bounds(), 5), b(packed.bounds(), 2);
    image_gradient(a, packed, packed.bounds(), {sigma});
    image_gradient(ImageView(wide).channel_range(2, 2),
                   ConstImageView(interleaved).channel_range(1, 1), packed.bounds(), {sigma});
    copy_channels(b, ConstImageView(wide).channel_range(2, 2), b.bounds());
    EXPECT_TRUE(same_bits(a, b)) << sigma;
  }
}

// ---------------------------------------------------------------------------------------------
// The formula

TEST(ShapeFromShading, SphereUnderFrontalLightWithinOneDegree) {
  Sphere sphere{257, 120};
  Image truth = sphere.normals();
  Image normals = sfs(render(truth, kFrontal), alpha_mask(truth), lit_by(kFrontal));
  // Interior: r < 0.95 of the radius. Beyond, the central difference straddles the silhouette.
  AngularErrorStats inner = angular_error(normals, truth, truth.bounds(), sphere.disk(0.95));
  EXPECT_LT(inner.mean_deg, 1.0);
  EXPECT_GT(inner.pixels, 0.85 * std::numbers::pi * 114 * 114);
  AngularErrorStats all = angular_error(normals, truth, truth.bounds());
  EXPECT_LT(all.mean_deg, 2.0);
  RecordProperty("inner_mean_deg", std::to_string(inner.mean_deg));
  RecordProperty("whole_disk_mean_deg", std::to_string(all.mean_deg));
  EXPECT_GT(all.pixels, 0.99 * std::numbers::pi * 120 * 120);
}

TEST(ShapeFromShading, SphereUnderObliqueLightWithinOneDegreeWhereLit) {
  Sphere sphere{257, 120};
  Image truth = sphere.normals();
  Image normals = sfs(render(truth, kOblique), alpha_mask(truth), lit_by(kOblique));
  AngularErrorStats inner = angular_error(normals, truth, truth.bounds(), sphere.disk(0.95));
  EXPECT_LT(inner.mean_deg, 1.0);
  RecordProperty("inner_mean_deg", std::to_string(inner.mean_deg));
  // The attached shadow (N·S ≤ 0) is invalid, and only it.
  int shadow_valid = 0, lit_invalid = 0;
  for (int y = 0; y < 257; ++y)
    for (int x = 0; x < 257; ++x) {
      if (truth.at(x, y, 3) == 0) continue;
      double shade = normal_at(truth, x, y).dot(kOblique);
      if (shade <= 0) shadow_valid += normals.at(x, y, 3) > 0;
      if (shade > 0.02 && sphere.r(x, y) < 0.95) lit_invalid += normals.at(x, y, 3) == 0;
    }
  EXPECT_EQ(shadow_valid, 0);
  EXPECT_EQ(lit_invalid, 0);
}

TEST(ShapeFromShading, TheOtherSignIsFarOff) {
  // The printed sign, N' = C·S + sqrt(1 − C²)·G/|G|, is the mirror of N through S: 2C·S − N.
  Sphere sphere{201, 90};
  Image truth = sphere.normals();
  for (const Eigen::Vector3f& light : {kFrontal, kOblique}) {
    Image normals = sfs(render(truth, light), alpha_mask(truth), lit_by(light));
    Image other = normals;
    for (int y = 0; y < 201; ++y)
      for (int x = 0; x < 201; ++x) {
        Eigen::Vector3f n = normal_at(normals, x, y);
        Eigen::Vector3f m = 2 * n.dot(light) * light - n;
        for (int c = 0; c < 3; ++c) other.at(x, y, c) = m[c];
      }
    double right = angular_error(normals, truth, truth.bounds(), sphere.disk(0.95)).mean_deg;
    double wrong = angular_error(other, truth, truth.bounds()).mean_deg;
    EXPECT_LT(right, 1.0);
    RecordProperty(light == kFrontal ? "frontal_other_sign_deg" : "oblique_other_sign_deg",
                   std::to_string(wrong));
    // Analytically 90° under frontal light (twice the mean slant of a hemisphere, 45°).
    EXPECT_GT(wrong, 40.0) << light.transpose();
    if (light == kFrontal) {
      EXPECT_NEAR(wrong, 90.0, 3.0);
    }
  }
}

TEST(ShapeFromShading, PlanesFacingTheCameraAreExactAndTiltedOnesKeepTheirSlant) {
  const Rect frame = Rect::from_size(32, 24);
  const auto plane = [&](const Eigen::Vector3f& n) {
    Image p(frame, 4);
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 32; ++x) {
        float* q = p.pixel(x, y);
        q[0] = n.x(), q[1] = n.y(), q[2] = n.z(), q[3] = 1;
      }
    return p;
  };
  // Facing the camera under an oblique light: a flat image, whose nearest-to-view candidate is
  // the truth.
  Image facing = plane({0, 0, 1});
  Image n1 = sfs(render(facing, kOblique), {}, lit_by(kOblique));
  AngularErrorStats e1 = angular_error(n1, facing, frame);
  EXPECT_EQ(e1.pixels, frame.area());
  EXPECT_LT(e1.max_deg, 0.01);

  // Tilted under an oblique light: only the angle to the light is known, and it is right.
  const Eigen::Vector3f tilted = Eigen::Vector3f(-0.3f, 0.2f, 0.93f).normalized();
  Image n2 = sfs(render(plane(tilted), kOblique), {}, lit_by(kOblique));
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      ASSERT_EQ(n2.at(x, y, 3), 1.0f);
      EXPECT_NEAR(angle_deg(normal_at(n2, x, y), kOblique), angle_deg(tilted, kOblique), 0.01);
    }

  // Tilted under a frontal light: every direction around the light is as good; invalid.
  Image n3 = sfs(render(plane(tilted), kFrontal), {}, lit_by(kFrontal));
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) EXPECT_EQ(n3.at(x, y, 3), 0.0f);

  // Facing the light: C = 1, N = S whatever the gradient.
  Image n4 = sfs(render(plane(kOblique), kOblique), {}, lit_by(kOblique));
  EXPECT_LT(angular_error(n4, plane(kOblique), frame).max_deg, 0.05);
}

TEST(ShapeFromShading, WrinklesAreExactOnTheirCrestsAndMirroredInTheirTroughs) {
  // z = a·sin(k·w), w = x cos φ + y_up sin φ: wrinkles of period 40 px at 30°, slopes up to 0.4.
  const int size = 160;
  const double phi = 30 / kDeg, k = 2 * std::numbers::pi / 40, a = 0.4 / k;
  Image truth(Rect::from_size(size, size), 4);
  std::vector<double> phase(std::size_t(size * size));
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      double w = x * std::cos(phi) + (size - 1 - y) * std::sin(phi);
      double slope = a * k * std::cos(k * w);
      Eigen::Vector3d n(-slope * std::cos(phi), -slope * std::sin(phi), 1);
      n.normalize();
      float* p = truth.pixel(x, y);
      p[0] = float(n.x()), p[1] = float(n.y()), p[2] = float(n.z()), p[3] = 1;
      phase[std::size_t(y * size + x)] = std::sin(k * w);
    }
  Image normals = sfs(render(truth, kFrontal), {}, lit_by(kFrontal));

  double crest_error = 0, trough_misfit = 0, slant_misfit = 0;
  int crest = 0, trough = 0;
  for (int y = 2; y < size - 2; ++y)
    for (int x = 2; x < size - 2; ++x) {
      if (normals.at(x, y, 3) == 0) continue;
      Eigen::Vector3f n = normal_at(normals, x, y), t = normal_at(truth, x, y);
      double error = angle_deg(n, t), slant = angle_deg(t, kFrontal);
      slant_misfit = std::max(slant_misfit, std::abs(angle_deg(n, kFrontal) - slant));
      double s = phase[std::size_t(y * size + x)];
      // Away from the inflections (s ≈ 0), where the image is flat along the wrinkle.
      if (s > 0.3) crest_error += error, ++crest;  // convex: z'' = −a k² sin < 0
      if (s < -0.3) trough_misfit = std::max(trough_misfit, std::abs(error - 2 * slant)), ++trough;
    }
  ASSERT_GT(crest, 5000);
  ASSERT_GT(trough, 5000);
  EXPECT_LT(crest_error / crest, 1.0);
  RecordProperty("crest_mean_deg", std::to_string(crest_error / crest));
  // The documented limit: concave, the tilt comes out mirrored through S (error = 2 × slant)...
  EXPECT_LT(trough_misfit, 1.0);
  // ...but the slant, from C alone, is right everywhere.
  EXPECT_LT(slant_misfit, 0.05);
}

TEST(ShapeFromShading, RangeAndAlbedoAreDividedOut) {
  // Ambient 0.1 and albedo 0.6 on the right half, 0.3 on the left: Imin/Imax and the albedo map
  // bring it back to the unit-albedo sphere.
  Sphere sphere{181, 80};
  Image truth = sphere.normals();
  Image photo(truth.bounds(), 1), albedo(truth.bounds(), 1);
  Image unit = render(truth, kOblique);
  for (int y = 0; y < 181; ++y)
    for (int x = 0; x < 181; ++x) {
      albedo.at(x, y, 0) = x < 90 ? 0.5f : 1.0f;
      photo.at(x, y, 0) = 0.6f * albedo.at(x, y, 0) * unit.at(x, y, 0) + 0.1f * albedo.at(x, y, 0);
    }
  ShapeFromShadingOptions o = lit_by(kOblique);
  o.imin = 0.1f, o.imax = 0.7f, o.albedo = albedo;
  Image normals = sfs(photo, alpha_mask(truth), o);
  EXPECT_LT(angular_error(normals, truth, truth.bounds(), sphere.disk(0.95)).mean_deg, 1.0);
}

TEST(ShapeFromShading, MaskedShadowClippedAndNonFinitePixelsAreInvalid) {
  Sphere sphere{101, 45};
  Image truth = sphere.normals();
  Image photo = render(truth, kFrontal, 1.0f, 0.05f);
  Image mask = alpha_mask(truth);
  mask.at(50, 40, 0) = 0;       // masked
  photo.at(45, 50, 0) = 0.05f;  // shadow: I ≤ Imin
  photo.at(55, 50, 0) = 1.25f;  // clipped: ≥ saturation
  photo.at(50, 60, 0) = std::numeric_limits<float>::quiet_NaN();
  ShapeFromShadingOptions o = lit_by(kFrontal);
  o.imin = 0.05f, o.imax = 1.05f, o.saturation = 1.2f;
  Image normals = sfs(photo, mask, o);
  for (auto [x, y] : {std::pair{50, 40}, {45, 50}, {55, 50}, {50, 60}, {2, 2}}) {
    EXPECT_EQ(normals.at(x, y, 3), 0.0f) << x << "," << y;
    EXPECT_EQ(normals.at(x, y, 0), 0.0f);
  }
  EXPECT_EQ(normals.at(50, 50, 3), 1.0f);
  // An unusable pixel reads as Imin in its neighbours' gradient, so nothing non-finite spreads.
  for (int y = 0; y < 101; ++y)
    for (int x = 0; x < 101; ++x)
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(normals.at(x, y, c)));
}

TEST(ShapeFromShading, BadLightsAndRangesAreBadInput) {
  Image photo(Rect::from_size(8, 8), 1, 0.5f), normals(Rect::from_size(8, 8), 4);
  const auto run = [&](ShapeFromShadingOptions o) {
    return error_kind_of([&] { shape_from_shading(normals, photo, {}, photo.bounds(), o); });
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(run(lit_by({0, 0, 0})), ErrorKind::BadInput);
  EXPECT_EQ(run(lit_by({nan, 0, 1})), ErrorKind::BadInput);
  EXPECT_EQ(run(lit_by({0.3f, 0, -1})), ErrorKind::BadInput);  // behind the subject
  ShapeFromShadingOptions flat = lit_by(kFrontal);
  flat.imin = flat.imax = 0.5f;
  EXPECT_EQ(run(flat), ErrorKind::BadInput);
  flat.imax = 0.2f;
  EXPECT_EQ(run(flat), ErrorKind::BadInput);
  try {
    unit_light({0, 0, 0}, "--light");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--light"), std::string::npos) << e.what();
  }
}

TEST(ShapeFromShading, NonUnitLightIsNormalised) {
  Sphere sphere{101, 45};
  Image truth = sphere.normals();
  Image photo = render(truth, kOblique);
  EXPECT_TRUE(same_bits(sfs(photo, {}, lit_by(kOblique)), sfs(photo, {}, lit_by(4 * kOblique))));
  EXPECT_FLOAT_EQ(unit_light({0, 3, 4}, "x").y(), 0.6f);
}

TEST(ShapeFromShading, TilesAndThreadCountsGiveTheSameBits) {
  Sphere sphere{150, 60};
  Image truth = sphere.normals();
  Image photo = render(truth, kOblique);
  std::mt19937 random(11);
  std::normal_distribution<float> noise(0, 0.02f);
  Image albedo(photo.bounds(), 1);
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 150; ++x) {
      photo.at(x, y, 0) += noise(random);
      albedo.at(x, y, 0) = 0.8f + 0.2f * float((x / 7 + y / 5) % 2);
    }
  Image mask = alpha_mask(truth);
  ShapeFromShadingOptions o = lit_by(kOblique);
  o.gradient.sigma = 1.5f;
  o.albedo = albedo;
  const auto run = [&] { return sfs(photo, mask, o); };

  Image whole = run();
  Image one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = run();
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = run();
  }
  EXPECT_TRUE(same_bits(whole, one));
  EXPECT_TRUE(same_bits(one, two));

  // Tiles of uneven sizes, each given its sources over the tile grown by the footprint.
  Image tiled(photo.bounds(), 4);
  const int r = shape_from_shading_footprint(o);
  for (int ty = 0; ty < 150; ty += 37)
    for (int tx = 0; tx < 150; tx += 41) {
      Rect tile = intersect({tx, ty, tx + 41, ty + 37}, photo.bounds());
      ShapeFromShadingOptions t = o;
      t.albedo = ConstImageView(albedo).cropped(tile.padded(r));
      shape_from_shading(tiled, ConstImageView(photo).cropped(tile.padded(r)),
                         ConstImageView(mask).cropped(tile.padded(r)), tile, t);
    }
  EXPECT_TRUE(same_bits(whole, tiled));
}

TEST(ShapeFromShading, StridedViewsGiveTheSameBitsAsPackedOnes) {
  // A photo wider than the engine's strips, in channel 1 of an RGB buffer, and the normals
  // written into channels 1-4 of a six-channel one: the strided loops against the packed.
  for (float sigma : {0.0f, 1.0f}) {
    ShapeFromShadingOptions o = lit_by(kOblique);
    o.gradient.sigma = sigma;
    const Rect bounds = Rect::from_size(gradient_strip_width(o.gradient, 2) + 37, 70);
    Image photo(bounds, 1), rgb(bounds, 3), mask(bounds, 1);
    for (int y = 0; y < bounds.y1; ++y)
      for (int x = 0; x < bounds.x1; ++x) {
        photo.at(x, y, 0) = 0.5f + 0.45f * std::sin(0.05f * float(x)) * std::cos(0.07f * float(y));
        mask.at(x, y, 0) = (x / 50 + y / 30) % 5 ? 1.0f : 0.0f;
      }
    copy_channels(ImageView(rgb).channel_range(1, 1), photo, bounds);
    Image packed = sfs(photo, mask, o), six(bounds, 6), strided(bounds, 4);
    shape_from_shading(ImageView(six).channel_range(1, 4), ConstImageView(rgb).channel_range(1, 1),
                       mask, bounds, o);
    copy_channels(strided, ConstImageView(six).channel_range(1, 4), bounds);
    EXPECT_TRUE(same_bits(packed, strided)) << sigma;
  }
}

TEST(ShapeFromShading, BothKernelsGiveTheSameBits) {
  // The AVX2 and AVX-512 row kernels (nodes/normals/shape_from_shading_formula.h) on rows of every
  // length up to 40, all cases mixed: tilted and flat, lit and not (given, or found from the
  // shading), C above 1, a gradient given as arrays and as central differences with and without the
  // source's edges; packed, strided, unaligned output.
  if (sfs_fastest_isa() != SfsIsa::avx512)
    GTEST_SKIP() << "this CPU has no x86-64-v4 (AVX-512): only the AVX2 kernel runs here";
  std::mt19937 random(21);
  std::uniform_real_distribution<float> value(-0.2f, 1.2f), slope(-0.3f, 0.3f);
  std::uniform_int_distribution<int> kind(0, 5);
  for (int variant = 0; variant < 4; ++variant) {
    const bool frontal = variant & 1, lit_from_shading = variant & 2;
    const Eigen::Vector3f s = frontal ? kFrontal : kOblique;
    // Imin 0.05, Imax 0.95, saturation 1.1 (some values above it).
    SfsFormula f{0.05f, 1 / 0.9f,
                 1.1f,  s.x(),
                 s.y(), s.z(),
                 0.8f,  0.6f,
                 0.0f,  frontal ? 1.0f : -std::numeric_limits<float>::infinity(),
                 1e-8f, lit_from_shading};
    for (int width = 1; width <= 40; ++width) {
      // Readable up to 48 elements, and the centre row one more either side
      // (nodes/image/central_differences.h).
      std::vector<float> shading(48), lit(48), gx(48), gy(48), center(50), above(48), below(48),
          next(4 * 48);  // stands for the next row of normals, which the kernel prefetches
      for (int x = 0; x < width; ++x) {
        const int k = kind(random);
        shading[x] = k == 0 ? 0.95f + 0.1f * value(random) : value(random);
        lit[x] = k == 1 ? 0.0f : 1.0f;
        gx[x] = k == 2 ? 0.0f : slope(random);
        gy[x] = k == 2 ? 0.0f : slope(random);
        center[x + 1] = value(random);
        above[x] = value(random);
        below[x] = k == 2 ? above[x] : value(random);
      }
      const float* channels[] = {shading.data(), lit.data()};
      GradientRow arrays{0, 0, width, gx.data(), gy.data(), {}, channels};
      GradientRow central{0, 0, width, nullptr, nullptr, {}, channels};
      central.central = {
          above.data(),       center.data() + 1,          below.data(),  width % 2 ? 1.0f : 0.5f,
          width % 3 ? 0 : -1, width % 4 ? width - 1 : -1, slope(random), slope(random)};
      for (const GradientRow* row : {&arrays, &central})
        for (const std::ptrdiff_t stride : {4, 6})
          for (const int offset : {0, 4}) {  // 64-byte aligned rows, and one pixel off
            // Images' pixels start on a cache line (nodes/image/image.h).
            const std::size_t floats = std::size_t(offset + width * stride + 16);
            Image out[2] = {Image(Rect::from_size(int(floats), 1), 1),
                            Image(Rect::from_size(int(floats), 1), 1)};
            for (int i = 0; i < 2; ++i) {
              std::fill(out[i].data(), out[i].data() + floats, -7.0f);
              sfs_normal_row(i ? SfsIsa::avx512 : SfsIsa::avx2)(
                  f, *row, out[i].data() + offset, stride,
                  {{above.data(), nullptr, nullptr}, next.data()});
            }
            EXPECT_EQ(std::memcmp(out[0].data(), out[1].data(), floats * sizeof(float)), 0)
                << "width " << width << (row->gx ? " arrays" : " central") << " stride " << stride
                << " offset " << offset;
          }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Intensity range and calibration

TEST(IntensityRange, NearestRankPercentilesInsideTheMask) {
  // Values 0..99 (v = x + 10·row); the mask keeps v < 50; a NaN is ignored.
  Image image(Rect::from_size(10, 10), 1), mask(Rect::from_size(10, 10), 1);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      image.at(x, y, 0) = float(x + 10 * y);
      mask.at(x, y, 0) = x + 10 * y < 50 ? 1.0f : 0.0f;
    }
  IntensityRange all = intensity_range(image, {}, image.bounds());
  EXPECT_EQ(all.pixels, 100);
  EXPECT_EQ(all.imin, 1.0f);   // rank round(0.01 · 99) = 1
  EXPECT_EQ(all.imax, 98.0f);  // rank round(0.99 · 99) = 98

  image.at(3, 0, 0) = std::numeric_limits<float>::quiet_NaN();  // drops value 3
  IntensityRangeOptions o;
  o.low_percentile = 10, o.high_percentile = 50;
  IntensityRange masked = intensity_range(image, mask, image.bounds(), o);
  // 49 values: 0, 1, 2, 4, ..., 49. Rank round(0.1 · 48) = 5 is 6; rank round(0.5 · 48) = 24 is 25.
  EXPECT_EQ(masked.pixels, 49);
  EXPECT_EQ(masked.imin, 6.0f);
  EXPECT_EQ(masked.imax, 25.0f);

  // With an albedo map the percentiles are of I / albedo.
  Image albedo(image.bounds(), 1, 2.0f);
  o.albedo = albedo;
  EXPECT_EQ(intensity_range(image, mask, image.bounds(), o).imax, 12.5f);
  EXPECT_EQ(intensity_range(image, Image(image.bounds(), 1), image.bounds()).pixels, 0);
}

TEST(IntensityRange, SphereCalibrationMeasuresAmbientAndPeak) {
  Sphere sphere{201, 90};
  Image truth = sphere.normals();
  for (const Eigen::Vector3f& light : {kFrontal, kOblique}) {
    // Albedo 0.7 and ambient 0.08: Imin = 0.08, Imax = 0.78.
    Image photo = render(truth, light, 0.7f, 0.08f);
    IntensityRange r = calibrate_sphere(photo, alpha_mask(truth), photo.bounds(), light);
    EXPECT_NEAR(r.imin, 0.08f, 0.005f) << light.transpose();
    EXPECT_NEAR(r.imax, 0.78f, 0.005f) << light.transpose();
    EXPECT_GT(r.pixels, 5000);
    // Percentiles cannot see the ambient under a frontal light: the darkest 1% is at C ≈ 0.1.
    if (light == kFrontal) {
      EXPECT_GT(intensity_range(photo, alpha_mask(truth), photo.bounds()).imin, 0.12f);
    }
  }
  Image photo = render(truth, kOblique);
  EXPECT_EQ(error_kind_of([&] { calibrate_sphere(photo, {}, photo.bounds(), kOblique); }),
            ErrorKind::BadInput);
  Image square(photo.bounds(), 1);
  for (int y = 20; y < 180; ++y)
    for (int x = 20; x < 180; ++x) square.at(x, y, 0) = 1;
  EXPECT_EQ(error_kind_of([&] { calibrate_sphere(photo, square, photo.bounds(), kOblique); }),
            ErrorKind::BadInput);
}

TEST(IntensityRange, CardCalibrationIsTheMedian) {
  Image card(Rect::from_size(5, 1), 1);
  const float values[] = {0.9f, 0.2f, 0.5f, 100.0f, 0.4f};
  for (int x = 0; x < 5; ++x) card.at(x, 0, 0) = values[x];
  EXPECT_EQ(calibrate_card(card, {}, card.bounds()), 0.5f);
  EXPECT_EQ(error_kind_of([&] { calibrate_card(card, Image(card.bounds(), 1), card.bounds()); }),
            ErrorKind::BadInput);
}

// ---------------------------------------------------------------------------------------------
// Light estimation

TEST(SilhouetteNormals, DiskInflatesToTheSphere) {
  Sphere sphere{161, 70};
  Image truth = sphere.normals();
  Image inflated = silhouette_normals(alpha_mask(truth), truth.bounds());
  EXPECT_LT(angular_error(inflated, truth, truth.bounds(), sphere.disk(0.9)).mean_deg, 1.0);
  EXPECT_LT(angular_error(inflated, truth, truth.bounds()).mean_deg, 2.0);
  for (int y = 0; y < 161; ++y)
    for (int x = 0; x < 161; ++x) ASSERT_EQ(inflated.at(x, y, 3), truth.at(x, y, 3));
}

TEST(LightEstimation, SphereUnderSeveralLightsWithinOneDegree) {
  Sphere sphere{201, 90};
  Image truth = sphere.normals();
  Image mask = alpha_mask(truth);
  double worst = 0;
  for (const Eigen::Vector3f& light :
       {kFrontal, kOblique, Eigen::Vector3f(-0.6f, 0.2f, 0.77f),
        Eigen::Vector3f(0.2f, -0.7f, 0.68f), Eigen::Vector3f(-0.5f, -0.5f, 0.5f)}) {
    const Eigen::Vector3f s = light.normalized();
    LightEstimate e = estimate_light(render(truth, s, 0.8f, 0.05f), mask, truth.bounds());
    double error = angle_deg(e.light, s);
    EXPECT_LT(error, 1.0) << s.transpose();
    RecordProperty(fmt_light(s), std::to_string(error));
    EXPECT_NEAR(e.imin, 0.05f, 0.02f);
    EXPECT_NEAR(e.imax, 0.85f, 0.02f);
    EXPECT_GT(e.contour_pixels, 100);
    worst = std::max(worst, error);
  }
  RecordProperty("worst_light_error_deg", std::to_string(worst));
}

TEST(LightEstimation, AnAlbedoMapIsDividedOut) {
  Sphere sphere{201, 90};
  Image truth = sphere.normals();
  Image photo = render(truth, kOblique), albedo(photo.bounds(), 1);
  for (int y = 0; y < 201; ++y)
    for (int x = 0; x < 201; ++x) {
      albedo.at(x, y, 0) = x < 100 ? 0.4f : 1.0f;
      photo.at(x, y, 0) *= albedo.at(x, y, 0);
    }
  LightEstimationOptions o;
  const double blind =
      angle_deg(estimate_light(photo, alpha_mask(truth), photo.bounds()).light, kOblique);
  o.albedo = albedo;
  const double divided =
      angle_deg(estimate_light(photo, alpha_mask(truth), photo.bounds(), o).light, kOblique);
  EXPECT_LT(divided, 1.0);
  EXPECT_GT(blind, 3.0);
}

TEST(LightEstimation, LargePhotosAreEstimatedAtReducedSize) {
  // 1500 × 320 pixels: reduced by 3 to 500 × 107 before the silhouette is inflated.
  const Rect frame{0, 0, 1500, 320};
  Image truth(frame, 4);
  for (int y = 0; y < 320; ++y)
    for (int x = 0; x < 1500; ++x) {
      double u = (x - 900.0) / 150, v = (160.0 - y) / 150, rr = u * u + v * v;
      if (rr >= 1) continue;
      float* p = truth.pixel(x, y);
      p[0] = float(u), p[1] = float(v), p[2] = float(std::sqrt(1 - rr)), p[3] = 1;
    }
  const Eigen::Vector3f s = Eigen::Vector3f(-0.6f, 0.2f, 0.77f).normalized();
  LightEstimate e = estimate_light(render(truth, s), alpha_mask(truth), frame);
  EXPECT_LT(angle_deg(e.light, s), 1.0);
}

TEST(LightEstimation, NoOutlineOrNoShadingIsBadInput) {
  Image photo(Rect::from_size(20, 20), 1, 0.5f);
  EXPECT_EQ(error_kind_of([&] { estimate_light(photo, {}, photo.bounds()); }), ErrorKind::BadInput);
  EXPECT_EQ(error_kind_of([&] { estimate_light(photo, Image(photo.bounds(), 1), photo.bounds()); }),
            ErrorKind::BadInput);
}

// ---------------------------------------------------------------------------------------------
// Denoising

Image with_noise(const Image& normals, float sigma, unsigned seed) {
  Image noisy = normals;
  std::mt19937 random(seed);
  std::normal_distribution<float> noise(0, sigma);
  for (int y = noisy.bounds().y0; y < noisy.bounds().y1; ++y)
    for (int x = noisy.bounds().x0; x < noisy.bounds().x1; ++x) {
      float* n = noisy.pixel(x, y);
      if (n[3] == 0) continue;
      Eigen::Vector3f v(n[0] + noise(random), n[1] + noise(random), n[2] + noise(random));
      v.normalize();
      n[0] = v.x(), n[1] = v.y(), n[2] = v.z();
    }
  return noisy;
}

// An independent reference: the Gaussian-weighted mean of valid normals, renormalised.
Image gaussian_blur(const Image& normals, float sigma, int radius) {
  Image out = normals;
  const Rect& b = normals.bounds();
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) {
      if (normals.at(x, y, 3) == 0) continue;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          if (!b.contains(x + dx, y + dy) || normals.at(x + dx, y + dy, 3) == 0) continue;
          double w = std::exp(-(dx * dx + dy * dy) / (2.0 * sigma * sigma));
          sum += w * normal_at(normals, x + dx, y + dy).cast<double>();
        }
      sum.normalize();
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = float(sum[c]);
    }
  return out;
}

Image bilateral(const Image& normals, const BilateralNormalsOptions& o) {
  Image out(normals.bounds(), 4);
  bilateral_normals(out, normals, normals.bounds(), o);
  return out;
}

TEST(BilateralNormals, LowersTheErrorOnANoisySphere) {
  Sphere sphere{161, 70};
  Image truth = sphere.normals();
  Image noisy = with_noise(truth, 0.1f, 5);
  BilateralNormalsOptions o;
  o.spatial_sigma = 2, o.range_sigma_deg = 20;
  double before = angular_error(noisy, truth, truth.bounds()).mean_deg;
  double after = angular_error(bilateral(noisy, o), truth, truth.bounds()).mean_deg;
  EXPECT_GT(before, 4.0);
  EXPECT_LT(after, 0.5 * before);
  RecordProperty("before_deg", std::to_string(before));
  RecordProperty("after_deg", std::to_string(after));
}

TEST(BilateralNormals, KeepsACreaseBetterThanAGaussian) {
  // A roof: normals (∓sin 35°, 0, cos 35°) left and right of x = 40, a 70° crease.
  const Rect frame = Rect::from_size(80, 40);
  Image truth(frame, 4);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 80; ++x) {
      float s = std::sin(35 / float(kDeg)) * (x < 40 ? -1.0f : 1.0f);
      float* n = truth.pixel(x, y);
      n[0] = s, n[1] = 0, n[2] = std::cos(35 / float(kDeg)), n[3] = 1;
    }
  Image noisy = with_noise(truth, 0.05f, 9);
  Image near_edge(frame, 1);
  for (int y = 0; y < 40; ++y)
    for (int x = 36; x < 44; ++x) near_edge.at(x, y, 0) = 1;
  BilateralNormalsOptions o;
  o.spatial_sigma = 2.5f, o.range_sigma_deg = 15;
  const int radius = bilateral_normals_footprint(o);
  double noise = angular_error(noisy, truth, frame, near_edge).mean_deg;
  double kept = angular_error(bilateral(noisy, o), truth, frame, near_edge).mean_deg;
  double blurred =
      angular_error(gaussian_blur(noisy, o.spatial_sigma, radius), truth, frame, near_edge)
          .mean_deg;
  EXPECT_LT(kept, noise);
  EXPECT_LT(kept, 0.5 * blurred) << "bilateral " << kept << "°, Gaussian " << blurred << "°";
  RecordProperty("noisy_deg", std::to_string(noise));
  RecordProperty("bilateral_deg", std::to_string(kept));
  RecordProperty("gaussian_deg", std::to_string(blurred));
  // With the range term off it is that Gaussian.
  o.range_sigma_deg = 0;
  EXPECT_NEAR(angular_error(bilateral(noisy, o), gaussian_blur(noisy, 2.5f, radius), frame).max_deg,
              0.0, 0.01);
}

TEST(BilateralNormals, AnIntensityGuideKeepsEdgesTheNormalsAreTooNoisyToShow) {
  // Steps the photo shows clearly, in normals buried in noise.
  const Rect frame = Rect::from_size(80, 40);
  Image truth(frame, 4), guide(frame, 1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 80; ++x) {
      float s = std::sin(25 / float(kDeg)) * (x < 40 ? -1.0f : 1.0f);
      float* n = truth.pixel(x, y);
      n[0] = s, n[1] = 0, n[2] = std::cos(25 / float(kDeg)), n[3] = 1;
      guide.at(x, y, 0) = x < 40 ? 0.3f : 0.7f;
    }
  Image noisy = with_noise(truth, 0.25f, 13);
  Image near_edge(frame, 1);
  for (int y = 0; y < 40; ++y)
    for (int x = 36; x < 44; ++x) near_edge.at(x, y, 0) = 1;
  BilateralNormalsOptions plain;
  plain.spatial_sigma = 2.5f, plain.range_sigma_deg = 0;
  BilateralNormalsOptions guided = plain;
  guided.guide = guide, guided.guide_sigma = 0.05f;
  double blurred = angular_error(bilateral(noisy, plain), truth, frame, near_edge).mean_deg;
  double kept = angular_error(bilateral(noisy, guided), truth, frame, near_edge).mean_deg;
  EXPECT_LT(kept, 0.7 * blurred) << "guided " << kept << "°, unguided " << blurred << "°";
}

TEST(BilateralNormals, InvalidPixelsAreNeitherUsedNorChanged) {
  Sphere sphere{61, 25};
  Image truth = with_noise(sphere.normals(), 0.05f, 2);
  Image a = truth, b = truth;
  // An invalid pixel inside the sphere holding garbage, different in a and b.
  for (Image* img : {&a, &b}) img->at(30, 30, 3) = 0;
  a.at(30, 30, 0) = 1, a.at(30, 30, 1) = 0, a.at(30, 30, 2) = 0;
  b.at(30, 30, 0) = 0, b.at(30, 30, 1) = -1, b.at(30, 30, 2) = 0;
  BilateralNormalsOptions o;
  Image fa = bilateral(a, o), fb = bilateral(b, o);
  for (int y = 0; y < 61; ++y)
    for (int x = 0; x < 61; ++x) {
      if (x == 30 && y == 30) continue;
      for (int c = 0; c < 4; ++c) ASSERT_EQ(fa.at(x, y, c), fb.at(x, y, c)) << x << "," << y;
      if (truth.at(x, y, 3) == 0)
        for (int c = 0; c < 4; ++c) ASSERT_EQ(fa.at(x, y, c), a.at(x, y, c));
      else
        ASSERT_NEAR(normal_at(fa, x, y).norm(), 1.0f, 1e-5f);
    }
  for (int c = 0; c < 4; ++c) EXPECT_EQ(fa.at(30, 30, c), a.at(30, 30, c));
}

TEST(BilateralNormals, AWindowWiderThanTheImageIsTheMeanOfItsValidNormals) {
  // σ = 5000 px on 24 × 24 pixels: every spatial weight is within 3e-5 of 1, so with no range
  // term each output is the normalised sum of all the valid normals (computed here in double).
  Sphere sphere{24, 10};
  Image normals = with_noise(sphere.normals(), 0.2f, 9);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x)
      if (normals.at(x, y, 3) > 0.5f) sum += normal_at(normals, x, y).cast<double>();
  const Eigen::Vector3f mean = sum.normalized().cast<float>();
  BilateralNormalsOptions o;
  o.spatial_sigma = 5000;
  o.range_sigma_deg = 0;
  const Image filtered = bilateral(normals, o);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x)
      if (normals.at(x, y, 3) > 0.5f) {
        ASSERT_LT((normal_at(filtered, x, y) - mean).norm(), 1e-4f) << x << "," << y;
      }

  o.spatial_sigma = kMaxBilateralRadius * 2.0f;
  EXPECT_EQ(error_kind_of([&] { bilateral(normals, o); }), ErrorKind::BadInput);
  o.spatial_sigma = 2;
  o.radius = kMaxBilateralRadius + 1;
  EXPECT_EQ(error_kind_of([&] { bilateral(normals, o); }), ErrorKind::BadInput);
}

TEST(BilateralNormals, TilesAndThreadCountsGiveTheSameBits) {
  Sphere sphere{120, 50};
  Image noisy = with_noise(sphere.normals(), 0.1f, 4);
  Image guide = render(sphere.normals(), kOblique);
  BilateralNormalsOptions o;
  o.guide = guide;
  Image whole = bilateral(noisy, o), one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = bilateral(noisy, o);
  }
  EXPECT_TRUE(same_bits(whole, one));
  Image tiled(noisy.bounds(), 4);
  const int r = bilateral_normals_footprint(o);
  for (int ty = 0; ty < 120; ty += 50)
    for (int tx = 0; tx < 120; tx += 33) {
      Rect tile = intersect({tx, ty, tx + 33, ty + 50}, noisy.bounds());
      BilateralNormalsOptions t = o;
      t.guide = ConstImageView(guide).cropped(tile.padded(r));
      bilateral_normals(tiled, ConstImageView(noisy).cropped(tile.padded(r)), tile, t);
    }
  EXPECT_TRUE(same_bits(whole, tiled));
}

// ---------------------------------------------------------------------------------------------
// Normals from depth

TEST(DepthNormals, SphereAndPlaneHeightFields) {
  Sphere sphere{161, 70};
  Image truth = sphere.normals();
  Image depth(truth.bounds(), 1), mask = alpha_mask(truth);
  for (int y = 0; y < 161; ++y)
    for (int x = 0; x < 161; ++x)
      depth.at(x, y, 0) = float(70 * std::sqrt(std::max(0.0, 1 - std::pow(sphere.r(x, y), 2))));
  Image normals(truth.bounds(), 4);
  normals_from_depth(normals, depth, mask, depth.bounds());
  EXPECT_LT(angular_error(normals, truth, truth.bounds(), sphere.disk(0.9)).mean_deg, 0.5);

  // z = 0.5·x + 0.25·y_up in units of 2 per pixel: N ∝ (−0.25, −0.125, 1); one-sided at edges.
  Image plane(Rect::from_size(9, 7), 1);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 9; ++x) plane.at(x, y, 0) = 0.5f * x + 0.25f * (6 - y);
  Image pn(plane.bounds(), 4);
  normals_from_depth(pn, plane, {}, plane.bounds(), {2.0f});
  const Eigen::Vector3f expected = Eigen::Vector3f(-0.25f, -0.125f, 1).normalized();
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 9; ++x) {
      EXPECT_EQ(pn.at(x, y, 3), 1.0f);
      EXPECT_LT(angle_deg(normal_at(pn, x, y), expected), 1e-3);
    }
}

}  // namespace
}  // namespace crease
