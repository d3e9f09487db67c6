// SPDX-License-Identifier: Apache-2.0
// Detail maps: normal_difference (with validity, masks and the high-pass), apply_detail (add and
// rnm) and blend_detail (plain and regional). Truth comes from hand-computed values, formulas
// evaluated independently in double precision, Eigen's own rotations, and naive per-pixel sums.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "nodes/detail/apply_detail.h"
#include "nodes/detail/blend_detail.h"
#include "nodes/detail/normal_difference.h"
#include "nodes/error.h"
#include "nodes/image/image.h"
#include "tests/expect_error.h"

namespace crease {
namespace {

constexpr double kPi = std::numbers::pi;

using PixelFn = std::function<void(int x, int y, float* p)>;

Image make_image(const Rect& bounds, int channels, const PixelFn& fn) {
  Image image(bounds, channels);
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x) fn(x, y, image.pixel(x, y));
  return image;
}

Image filled(const Rect& bounds, std::initializer_list<float> value) {
  std::vector<float> v(value);
  return make_image(bounds, int(v.size()),
                    [&](int, int, float* p) { std::copy(v.begin(), v.end(), p); });
}

/// Same bits in the first four channels over `region` (NaN compares by its bits too).
bool bit_equal(const ConstImageView& a, const ConstImageView& b, const Rect& region) {
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x)
      if (std::memcmp(a.pixel(x, y), b.pixel(x, y), 4 * sizeof(float)) != 0) return false;
  return true;
}

Eigen::Vector3d rgb(const ConstImageView& v, int x, int y) {
  const float* p = v.pixel(x, y);
  return {p[0], p[1], p[2]};
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / kPi;
}

/// The tiles of `whole`: a grid of `tw` × `th` pieces, the last ones smaller.
std::vector<Rect> tiles(const Rect& whole, int tw, int th) {
  std::vector<Rect> out;
  for (int y = whole.y0; y < whole.y1; y += th)
    for (int x = whole.x0; x < whole.x1; x += tw)
      out.push_back({x, y, std::min(x + tw, whole.x1), std::min(y + th, whole.y1)});
  return out;
}

using test::error_kind_of;

/// Unit normals that vary smoothly and cover tilts up to ~70°, different per `seed`.
Image smooth_normals(const Rect& bounds, double seed) {
  return make_image(bounds, 4, [&](int x, int y, float* p) {
    double a = 1.2 * std::sin(0.031 * x + seed) * std::cos(0.017 * y - seed);
    double b = 2 * kPi * std::sin(0.011 * (x + y) + 2 * seed);
    Eigen::Vector3d n(std::sin(a) * std::cos(b), std::sin(a) * std::sin(b), std::cos(a));
    p[0] = float(n.x());
    p[1] = float(n.y());
    p[2] = float(n.z());
    p[3] = 1;
  });
}

// ---------------------------------------------------------------------------------------------
// normal_difference

TEST(NormalDifference, HandComputedValues) {
  const Rect r = Rect::from_size(1, 1);
  Image e = filled(r, {0.6f, 0.0f, 0.8f, 1.0f}), n = filled(r, {0.0f, 0.0f, 1.0f, 1.0f});
  Image d(r, 4);
  normal_difference(d, e, n, {}, r);
  EXPECT_FLOAT_EQ(d.at(0, 0, 0), 0.6f);
  EXPECT_FLOAT_EQ(d.at(0, 0, 1), 0.0f);
  EXPECT_FLOAT_EQ(d.at(0, 0, 2), -0.2f);
  EXPECT_EQ(d.at(0, 0, 3), 1.0f);
}

TEST(NormalDifference, AnalyticMapsOnOffsetBounds) {
  // E tilts about y by a(x) = 0.02 x, N about x by b(y) = 0.01 y; D = E − N per component.
  const Rect r{-7, 11, 53, 47};
  auto expression = [](int x) {
    return Eigen::Vector3d(std::sin(0.02 * x), 0, std::cos(0.02 * x));
  };
  auto neutral = [](int y) { return Eigen::Vector3d(0, std::sin(0.01 * y), std::cos(0.01 * y)); };
  Image e = make_image(r, 4, [&](int x, int, float* p) {
    Eigen::Vector3d v = expression(x);
    p[0] = float(v.x()), p[1] = float(v.y()), p[2] = float(v.z()), p[3] = 1;
  });
  Image n = make_image(r, 3, [&](int, int y, float* p) {  // no A: all valid
    Eigen::Vector3d v = neutral(y);
    p[0] = float(v.x()), p[1] = float(v.y()), p[2] = float(v.z());
  });
  Image d(r, 4);
  normal_difference(d, e, n, {}, r);
  double worst = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      worst = std::max(worst, (rgb(d, x, y) - (expression(x) - neutral(y))).cwiseAbs().maxCoeff());
      ASSERT_EQ(d.at(x, y, 3), 1.0f);
    }
  EXPECT_LT(worst, 1e-7);
}

TEST(NormalDifference, ValidityAndMaskRules) {
  const Rect r = Rect::from_size(6, 1);
  // Per pixel: (A_e, A_n, mask) and the A expected: v·clamp(mask), v = clamp(A_e)·clamp(A_n).
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float ae[] = {1, 0, 1, 0.5f, 1, nan};
  const float an[] = {1, 1, 0, 0.8f, 1, 1};
  const float m[] = {1, 1, 1, 0.5f, 2.0f, 1};
  const float expected_a[] = {1, 0, 0, 0.2f, 1, 0};
  Image e = make_image(
      r, 4, [&](int x, int, float* p) { p[0] = 0.3f, p[1] = -0.4f, p[2] = 0.866f, p[3] = ae[x]; });
  Image n = make_image(
      r, 4, [&](int x, int, float* p) { p[0] = 0.1f, p[1] = 0.2f, p[2] = 0.97f, p[3] = an[x]; });
  Image mask = make_image(r, 1, [&](int x, int, float* p) { p[0] = m[x]; });
  Image d(r, 4, -1.0f);
  normal_difference(d, e, n, mask, r);
  for (int x = 0; x < 6; ++x) {
    SCOPED_TRACE(x);
    EXPECT_FLOAT_EQ(d.at(x, 0, 3), expected_a[x]);
    const bool valid = expected_a[x] > 0 || x == 4;
    // Where valid, D is E − N whatever the weights (a soft A does not scale D).
    EXPECT_EQ(d.at(x, 0, 0), valid ? 0.3f - 0.1f : 0.0f);
    EXPECT_EQ(d.at(x, 0, 1), valid ? -0.4f - 0.2f : 0.0f);
    EXPECT_EQ(d.at(x, 0, 2), valid ? 0.866f - 0.97f : 0.0f);
  }
}

TEST(NormalDifference, NonFiniteValuesAreInvalidPixelsWithAndWithoutHighpass) {
  // A NaN or an infinity on either side, or a difference that overflows float, is not a
  // difference: A = 0 and RGB = 0 there, and (with the high-pass) its neighbours' low-pass does
  // not see it, so they equal the same maps with that pixel marked invalid by its alpha.
  const Rect r = Rect::from_size(9, 7);
  const float inf = std::numeric_limits<float>::infinity(), big = 3e38f;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Image clean_e = smooth_normals(r, 0.3), n = smooth_normals(r, 1.1);
  Image e = clean_e, marked = clean_e;
  struct Bad {
    int x, y, channel;
    float value;
  };
  for (const Bad& b : {Bad{2, 3, 0, nan}, Bad{5, 1, 1, inf}, Bad{7, 5, 2, -inf}}) {
    e.pixel(b.x, b.y)[b.channel] = b.value;
    marked.pixel(b.x, b.y)[3] = 0;
  }
  Image n_big = n;
  n_big.pixel(1, 6)[0] = -big, e.pixel(1, 6)[0] = big;  // finite, but e − n overflows
  marked.pixel(1, 6)[3] = 0;
  for (int radius : {0, 3}) {
    SCOPED_TRACE(radius);
    Image d(r, 4, -1.0f), expected(r, 4, -1.0f);
    normal_difference(d, e, n_big, {}, r, {radius});
    normal_difference(expected, marked, n, {}, r, {radius});
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x)
        for (int c = 0; c < 4; ++c) EXPECT_TRUE(std::isfinite(d.at(x, y, c))) << x << "," << y;
    EXPECT_EQ(d.at(2, 3, 3), 0.0f);
    EXPECT_EQ(d.at(5, 1, 0), 0.0f);
    EXPECT_EQ(d.at(1, 6, 3), 0.0f);
    // Every other pixel: the bits of the maps whose bad pixels are invalid by alpha (pixel
    // (1, 6) differs only in x, which the marked run's neighbours never read as valid).
    EXPECT_TRUE(bit_equal(d, expected, r));
  }
}

TEST(NormalDifference, ErrorsForBadArguments) {
  const Rect r = Rect::from_size(4, 4);
  Image e = filled(r, {0, 0, 1, 1}), n = filled(r, {0, 0, 1, 1}), d(r, 4), d3(r, 3);
  EXPECT_EQ(error_kind_of([&] { normal_difference(d, e, n, {}, r, {-1}); }), ErrorKind::BadInput);
  EXPECT_EQ(error_kind_of([&] { normal_difference(d3, e, n, {}, r); }), ErrorKind::Processing);
  Image small = filled(Rect::from_size(3, 4), {0, 0, 1, 1});
  EXPECT_EQ(error_kind_of([&] { normal_difference(d, small, n, {}, r); }), ErrorKind::Processing);
  Image small_mask = filled(Rect::from_size(4, 3), {1});
  EXPECT_EQ(error_kind_of([&] { normal_difference(d, e, n, small_mask, r); }),
            ErrorKind::Processing);
}

// The high-pass test's input: N = (0, 0, 1) and E = N + D, D_x = ramp + wrinkle band, where the
// ramp is linear (the drift a pose or lighting change puts in) and the wrinkles a 6-pixel-period
// sinusoid in the rows [40, 120). The op subtracts as given, so E need not be unit length.
constexpr int kHpSize = 160, kHpRadius = 24, kBandTop = 40, kBandBottom = 120;
constexpr double kWrinklePeriod = 6, kWrinkleAmplitude = 0.05;

double ramp(int x, int y) {
  return 0.002 * x - 0.0015 * y + 0.1;
}
double wrinkle(int x, int y) {
  return y >= kBandTop && y < kBandBottom
             ? kWrinkleAmplitude * std::sin(2 * kPi * x / kWrinklePeriod)
             : 0.0;
}

struct HighpassInput {
  Image expression, neutral;
};

HighpassInput highpass_input(const Rect& r) {
  HighpassInput in;
  in.neutral = filled(r, {0, 0, 1, 1});
  in.expression = make_image(r, 4, [](int x, int y, float* p) {
    p[0] = float(ramp(x, y) + wrinkle(x, y));
    p[1] = float(0.5 * ramp(x, y));  // a ramp alone
    p[2] = 1, p[3] = 1;
  });
  return in;
}

TEST(NormalDifference, HighpassRemovesRampAndKeepsWrinkles) {
  const Rect r = Rect::from_size(kHpSize, kHpSize);
  HighpassInput in = highpass_input(r);
  Image plain(r, 4), hp(r, 4);
  normal_difference(plain, in.expression, in.neutral, {}, r);
  normal_difference(hp, in.expression, in.neutral, {}, r, {kHpRadius});

  // The gain the filter should have at the wrinkles' frequency, from its definition (Gaussian,
  // σ = R/3, truncated at R, normalised), evaluated independently in double precision.
  const double sigma = kHpRadius / 3.0;
  double sum = 0, cos_sum = 0;
  for (int k = -kHpRadius; k <= kHpRadius; ++k) {
    double g = std::exp(-0.5 * k * k / (sigma * sigma));
    sum += g;
    cos_sum += g * std::cos(2 * kPi * k / kWrinklePeriod);
  }
  const double gain = 1 - cos_sum / sum;

  // Where the filter window lies inside the image and inside or outside the band entirely, the
  // high-passed D is exactly the wrinkle times that gain: the ramp is gone.
  double ramp_left = 0, ramp_before = 0, band_error = 0, kept = 0;
  for (int y = kHpRadius; y < kHpSize - kHpRadius; ++y)
    for (int x = kHpRadius; x < kHpSize - kHpRadius; ++x) {
      const bool inside = y >= kBandTop + kHpRadius && y < kBandBottom - kHpRadius;
      const bool outside = y + kHpRadius < kBandTop || y - kHpRadius >= kBandBottom;
      ramp_left = std::max(ramp_left, std::abs(double(hp.at(x, y, 1))));
      ramp_before = std::max(ramp_before, std::abs(double(plain.at(x, y, 1))));
      if (outside) ramp_left = std::max(ramp_left, std::abs(double(hp.at(x, y, 0))));
      if (inside) {
        band_error = std::max(band_error, std::abs(hp.at(x, y, 0) - gain * wrinkle(x, y)));
        kept = std::max(kept, std::abs(double(hp.at(x, y, 0))));
      }
    }
  std::printf("high-pass R=%d: ramp %.4f -> %.2e; wrinkle amplitude %.4f -> %.4f (gain %.4f)\n",
              kHpRadius, ramp_before, ramp_left, kWrinkleAmplitude, kept, gain);
  EXPECT_GT(ramp_before, 0.1);
  EXPECT_LT(ramp_left, 1e-5);
  EXPECT_GT(gain, 0.99);  // a 6-pixel period is well inside the kept band at R = 24
  EXPECT_LT(band_error, 1e-5);
  // Pixels sample sin(2πx/6) at multiples of 60°, so the sampled peak is sin 60° of the amplitude.
  EXPECT_NEAR(kept, gain * kWrinkleAmplitude * std::sin(kPi / 3), 1e-5);
}

TEST(NormalDifference, HighpassIgnoresInvalidPixelsAndMasks) {
  // Invalid pixels (garbage behind A = 0) must not leak into the low-pass, and a mask must not
  // change what the low-pass measures: with a constant D, D − L = 0 wherever valid.
  const Rect r = Rect::from_size(64, 48);
  Image n = filled(r, {0, 0, 1, 1});
  Image e = make_image(r, 4, [](int x, int y, float* p) {
    const bool hole = x > 20 && x < 30 && y > 10 && y < 30;
    p[0] = hole ? 1e6f : 0.2f, p[1] = hole ? -1e6f : -0.1f, p[2] = 1, p[3] = hole ? 0.0f : 1.0f;
  });
  Image mask = make_image(r, 1, [](int x, int, float* p) { p[0] = x < 32 ? 1.0f : 0.25f; });
  Image d(r, 4);
  normal_difference(d, e, n, mask, r, {10});
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      ASSERT_NEAR(d.at(x, y, 0), 0.0f, 1e-6f) << x << "," << y;
      ASSERT_NEAR(d.at(x, y, 1), 0.0f, 1e-6f) << x << "," << y;
      const bool hole = x > 20 && x < 30 && y > 10 && y < 30;
      ASSERT_EQ(d.at(x, y, 3), hole ? 0.0f : (x < 32 ? 1.0f : 0.25f));
    }
}

TEST(NormalDifference, TilesThreadsAndFootprintGiveTheWhole) {
  const Rect r{3, -5, 3 + 150, -5 + 130};
  HighpassInput in = highpass_input(r);
  for (int radius : {0, 9}) {
    SCOPED_TRACE(radius);
    const NormalDifferenceOptions options{radius};
    Image whole(r, 4), one(r, 4), tiled(r, 4), hosted(r, 4), short_hosted(r, 4);
    tbb::task_arena(2).execute(
        [&] { normal_difference(whole, in.expression, in.neutral, {}, r, options); });
    tbb::task_arena(1).execute(
        [&] { normal_difference(one, in.expression, in.neutral, {}, r, options); });
    EXPECT_TRUE(bit_equal(whole, one, r));

    const int footprint = normal_difference_footprint(options);
    EXPECT_EQ(footprint, radius);
    for (const Rect& t : tiles(r, 37, 23)) {
      normal_difference(tiled, in.expression, in.neutral, {}, t, options);
      // A host that supplies only the tile padded by the footprint gets the same pixels...
      const Rect held = t.padded(footprint);
      normal_difference(hosted, in.expression.view().cropped(held), in.neutral.view().cropped(held),
                        {}, t, options);
      // ...and one that supplies less does not (the footprint is not larger than it must be).
      const Rect less = t.padded(std::max(0, footprint - 1));
      normal_difference(short_hosted, in.expression.view().cropped(less),
                        in.neutral.view().cropped(less), {}, t, options);
    }
    EXPECT_TRUE(bit_equal(whole, tiled, r));
    EXPECT_TRUE(bit_equal(whole, hosted, r));
    if (radius > 0) {
      EXPECT_FALSE(bit_equal(whole, short_hosted, r));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// apply_detail

Image apply(const ConstImageView& base, const ConstImageView& detail, const ConstImageView& neutral,
            DetailMode mode, float strength) {
  Image out(base.bounds(), 4);
  apply_detail(out, base, detail, neutral, base.bounds(), {strength, mode});
  return out;
}

TEST(ApplyDetail, AddHandComputedValues) {
  const Rect r = Rect::from_size(1, 1);
  Image base = filled(r, {0, 0, 1, 1}), d = filled(r, {0.6f, 0, -0.2f, 1});
  Image full = apply(base, d, {}, DetailMode::Add, 1);
  EXPECT_FLOAT_EQ(full.at(0, 0, 0), 0.6f);
  EXPECT_FLOAT_EQ(full.at(0, 0, 2), 0.8f);
  // s = 0.5: normalize(0.3, 0, 0.9) = (1, 0, 3)/√10.
  Image half = apply(base, d, {}, DetailMode::Add, 0.5f);
  EXPECT_FLOAT_EQ(half.at(0, 0, 0), float(1 / std::sqrt(10.0)));
  EXPECT_FLOAT_EQ(half.at(0, 0, 2), float(3 / std::sqrt(10.0)));
  EXPECT_EQ(half.at(0, 0, 3), 1.0f);
}

TEST(ApplyDetail, RnmOnTheNeutralAtStrengthOneGivesTheExpression) {
  const Rect r = Rect::from_size(96, 64);
  Image neutral = smooth_normals(r, 0.3);
  // The neutral turned by up to 150° (growing along x) about an axis in the image plane.
  Image expression = make_image(r, 4, [&](int x, int y, float* p) {
    const double phi = 0.05 * y;
    Eigen::AngleAxisd turn(150 * kPi / 180 * x / (r.x1 - 1),
                           Eigen::Vector3d(std::cos(phi), std::sin(phi), 0));
    const Eigen::Vector3d e = turn * rgb(neutral, x, y);
    p[0] = float(e.x()), p[1] = float(e.y()), p[2] = float(e.z()), p[3] = 1;
  });
  Image d(r, 4);
  normal_difference(d, expression, neutral, {}, r);
  double worst_implicit = 0, worst_explicit = 0, largest_angle = 0;
  Image implicit = apply(neutral, d, {}, DetailMode::Rnm, 1);
  Image explicit_neutral = apply(neutral, d, neutral, DetailMode::Rnm, 1);
  for (int y = 0; y < r.y1; ++y)
    for (int x = 0; x < r.x1; ++x) {
      const Eigen::Vector3d want = rgb(expression, x, y);
      worst_implicit = std::max(worst_implicit, (rgb(implicit, x, y) - want).norm());
      worst_explicit = std::max(worst_explicit, (rgb(explicit_neutral, x, y) - want).norm());
      largest_angle = std::max(largest_angle, angle_deg(rgb(neutral, x, y), want));
    }
  std::printf(
      "rnm(N_neutral, s=1) vs N_expression: max |error| %.2e (%.2e with --neutral); "
      "detail angles up to %.1f deg\n",
      worst_implicit, worst_explicit, largest_angle);
  EXPECT_GT(largest_angle, 140);  // the set includes large rotations
  EXPECT_LT(worst_implicit, 1e-6);
  EXPECT_LT(worst_explicit, 1e-6);
}

TEST(ApplyDetail, RnmKeepsAngleWhereAddFlattens) {
  // Base = neutral = (0, 0, 1); the expression tilted by θ. Rnm turns by exactly s·θ; add by the
  // chord's angle atan(s sin θ / (1 + s (cos θ − 1))), less than s·θ for s > 1.
  const double thetas[] = {20, 40, 60, 80};
  const float strengths[] = {0.5f, 2.0f, 3.0f};
  const Rect r = Rect::from_size(4, 3);
  Image base = filled(r, {0, 0, 1, 1});
  Image d = make_image(r, 4, [&](int x, int, float* p) {
    const double t = thetas[x] * kPi / 180;
    p[0] = float(std::sin(t)), p[1] = 0, p[2] = float(std::cos(t) - 1), p[3] = 1;
  });
  std::printf("  theta   s   rnm angle   add angle   expected\n");
  for (int si = 0; si < 3; ++si) {
    const float s = strengths[si];
    Image rnm = apply(base, d, {}, DetailMode::Rnm, s),
          add = apply(base, d, {}, DetailMode::Add, s);
    for (int x = 0; x < 4; ++x) {
      const double want = s * thetas[x];
      const Eigen::Vector3d z(0, 0, 1);
      // Angles above 180° come back as 360° − angle: compare the direction, not atan2's range.
      const double t = want * kPi / 180;
      const Eigen::Vector3d want_n(std::sin(t), 0, std::cos(t));
      const double rnm_angle = angle_deg(z, rgb(rnm, x, 0)),
                   add_angle = angle_deg(z, rgb(add, x, 0));
      std::printf("  %5.0f %4.1f  %9.3f  %9.3f  %9.3f\n", thetas[x], s, rnm_angle, add_angle, want);
      EXPECT_NEAR(rgb(rnm, x, 0).norm(), 1.0, 1e-6);
      EXPECT_NEAR(rgb(add, x, 0).norm(), 1.0, 1e-6);
      EXPECT_LT((rgb(rnm, x, 0) - want_n).norm(), 2e-6) << thetas[x] << " " << s;
      const double chord = std::atan2(s * std::sin(thetas[x] * kPi / 180),
                                      1 + s * (std::cos(thetas[x] * kPi / 180) - 1)) *
                           180 / kPi;
      EXPECT_NEAR(add_angle, std::abs(chord) > 180 ? 360 - std::abs(chord) : std::abs(chord), 1e-3);
      if (s > 1) {
        EXPECT_LT(add_angle, want - 1);  // flattened: by 2° at 20° × 2, 123° at 80° × 3
      }
    }
  }
}

TEST(ApplyDetail, RnmMatchesEigenRotationOnAnotherBase) {
  // An independent construction: the quaternion from two vectors, as angle-axis, angle × s.
  const Rect r = Rect::from_size(40, 30);
  Image neutral = smooth_normals(r, 0.7), expression = smooth_normals(r, 2.6),
        base = smooth_normals(r, -1.1);
  Image d(r, 4);
  normal_difference(d, expression, neutral, {}, r);
  for (float s : {0.4f, 1.0f, 1.7f}) {
    Image out = apply(base, d, neutral, DetailMode::Rnm, s);
    double worst = 0;
    for (int y = 0; y < r.y1; ++y)
      for (int x = 0; x < r.x1; ++x) {
        const Eigen::Vector3d n0 = rgb(neutral, x, y).normalized(),
                              n1 = (rgb(neutral, x, y) + rgb(d, x, y)).normalized();
        Eigen::AngleAxisd aa(Eigen::Quaterniond::FromTwoVectors(n0, n1));
        const Eigen::Vector3d want =
            Eigen::AngleAxisd(s * aa.angle(), aa.axis()) * rgb(base, x, y).normalized();
        worst = std::max(worst, (rgb(out, x, y) - want).norm());
      }
    EXPECT_LT(worst, 2e-5) << "strength " << s;
  }
}

TEST(ApplyDetail, RnmAntiparallelIsDeterministic) {
  const Rect r = Rect::from_size(1, 1);
  Image base = filled(r, {0, 0, 1, 1}), d = filled(r, {0, 0, -2, 1});  // E = −N
  Image full = apply(base, d, {}, DetailMode::Rnm, 1),
        half = apply(base, d, {}, DetailMode::Rnm, 0.5f);
  EXPECT_LT((rgb(full, 0, 0) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-6);
  EXPECT_NEAR(angle_deg(rgb(half, 0, 0), Eigen::Vector3d(0, 0, 1)), 90.0, 1e-4);
  EXPECT_NEAR(rgb(half, 0, 0).norm(), 1.0, 1e-6);
  Image again = apply(base, d, {}, DetailMode::Rnm, 0.5f);
  EXPECT_TRUE(bit_equal(half, again, r));
}

TEST(ApplyDetail, ValidityRules) {
  const Rect r = Rect::from_size(4, 1);
  // Pixel 0: all valid. 1: base invalid → RGBA 0. 2: detail invalid → the base. 3: detail A = 0.5
  // at s = 1 → the same as A = 1 at s = 0.5.
  const float base_a[] = {1, 0, 1, 1}, detail_a[] = {1, 1, 0, 0.5f};
  Image base = make_image(
      r, 4, [&](int x, int, float* p) { p[0] = 0, p[1] = 0.6f, p[2] = 0.8f, p[3] = base_a[x]; });
  Image d = make_image(r, 4, [&](int x, int, float* p) {
    p[0] = 0.5f, p[1] = -0.2f, p[2] = 0.1f, p[3] = detail_a[x];
  });
  Image one_pixel = filled(Rect::from_size(1, 1), {0, 0.6f, 0.8f, 1});
  Image d_full = filled(Rect::from_size(1, 1), {0.5f, -0.2f, 0.1f, 1});
  for (DetailMode mode : {DetailMode::Add, DetailMode::Rnm}) {
    Image out = apply(base, d, {}, mode, 1);
    Image half = apply(one_pixel, d_full, {}, mode, 0.5f);
    EXPECT_EQ(out.at(1, 0, 0), 0.0f);
    EXPECT_EQ(out.at(1, 0, 3), 0.0f);
    EXPECT_FLOAT_EQ(out.at(2, 0, 1), 0.6f);
    EXPECT_FLOAT_EQ(out.at(2, 0, 2), 0.8f);
    for (int c = 0; c < 4; ++c) EXPECT_FLOAT_EQ(out.at(3, 0, c), half.at(0, 0, c)) << c;
    EXPECT_GT(angle_deg(rgb(out, 0, 0), rgb(base, 0, 0)), 20);  // pixel 0 did move
  }
  EXPECT_EQ(error_kind_of([&] {
              apply(base, d, {}, DetailMode::Add, std::numeric_limits<float>::infinity());
            }),
            ErrorKind::BadInput);
}

TEST(ApplyDetail, TilesAndThreadsGiveTheWhole) {
  const Rect r{-20, 4, 180, 204};
  Image neutral = smooth_normals(r, 0.2), expression = smooth_normals(r, 1.3),
        base = smooth_normals(r, 2.2);
  Image d(r, 4);
  normal_difference(d, expression, neutral, {}, r);
  for (DetailMode mode : {DetailMode::Add, DetailMode::Rnm}) {
    Image whole(r, 4), one(r, 4), tiled(r, 4);
    tbb::task_arena(2).execute([&] { apply_detail(whole, base, d, {}, r, {1.5f, mode}); });
    tbb::task_arena(1).execute([&] { apply_detail(one, base, d, {}, r, {1.5f, mode}); });
    for (const Rect& t : tiles(r, 41, 57)) apply_detail(tiled, base, d, {}, t, {1.5f, mode});
    EXPECT_TRUE(bit_equal(whole, one, r));
    EXPECT_TRUE(bit_equal(whole, tiled, r));
  }
}

// ---------------------------------------------------------------------------------------------
// blend_detail

/// Difference maps with distinct values per map, pixel and channel, and validity in (0, 1].
std::vector<Image> random_details(const Rect& r, int n, unsigned seed, int channels = 4) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-0.5f, 0.5f), validity(0.05f, 1.0f);
  std::vector<Image> maps;
  for (int i = 0; i < n; ++i)
    maps.push_back(make_image(r, channels, [&](int, int, float* p) {
      for (int c = 0; c < channels; ++c) p[c] = c == 3 ? validity(rng) : value(rng);
    }));
  return maps;
}

std::vector<ConstImageView> views(const std::vector<Image>& images) {
  return {images.begin(), images.end()};
}

/// The naive blend: per pixel, Σ c_i D_i over the maps in order, in float; A = min of the used.
Image naive_blend(const std::vector<ConstImageView>& maps, const std::vector<float>& w,
                  const Rect& r) {
  return make_image(r, 4, [&](int x, int y, float* p) {
    float acc[3] = {0, 0, 0}, a = 1;
    for (std::size_t i = 0; i < maps.size(); ++i) {
      if (w[i] == 0) continue;
      const float* d = maps[i].pixel(x, y);
      for (int c = 0; c < 3; ++c) acc[c] += w[i] * d[c];
      a = std::min(a, d[3]);
    }
    std::copy(acc, acc + 3, p);
    p[3] = a;
  });
}

TEST(BlendDetail, MatchesTheNaivePerPixelSum) {
  // Odd width (a partial block at the end of each row) and offset bounds.
  const Rect r{5, -3, 5 + 37, -3 + 11};
  for (int n : {1, 2, 5, 9}) {
    SCOPED_TRACE(n);
    std::vector<Image> maps = random_details(r, n, 17 + unsigned(n));
    std::vector<float> w;
    for (int i = 0; i < n; ++i) w.push_back(i == 1 ? 0.0f : 0.1f + 0.07f * float(i));
    Image out(r, 4);
    blend_detail(out, views(maps), r, {w});
    Image want = naive_blend(views(maps), w, r);
    EXPECT_TRUE(bit_equal(out, want, r));
  }
}

TEST(BlendDetail, StridedViewsUnusedMapsNoMapsAndAliasing) {
  const Rect r = Rect::from_size(29, 7);
  // RGBA inside 6-channel pixels: a view whose pixel stride is not 16 bytes.
  std::vector<Image> wide = random_details(r, 3, 5, 6);
  std::vector<ConstImageView> strided;
  for (const Image& m : wide) strided.push_back(m.view().channel_range(0, 4));
  std::vector<Image> packed;
  for (const Image& m : wide) {
    Image p(r, 4);
    for (int y = 0; y < r.y1; ++y)
      for (int x = 0; x < r.x1; ++x) std::memcpy(p.pixel(x, y), m.pixel(x, y), 16);
    packed.push_back(std::move(p));
  }
  const std::vector<float> w{0.2f, 0.5f, 0.3f};
  Image from_strided(r, 4), from_packed(r, 4);
  blend_detail(from_strided, strided, r, {w});
  blend_detail(from_packed, views(packed), r, {w});
  EXPECT_TRUE(bit_equal(from_strided, from_packed, r));

  // A map with weight 0 is not read: NaN in it cannot reach the result.
  std::vector<Image> with_nan = packed;
  with_nan.push_back(filled(r, {std::nanf(""), std::nanf(""), std::nanf(""), std::nanf("")}));
  Image skipped(r, 4);
  blend_detail(skipped, views(with_nan), r, {{0.2f, 0.5f, 0.3f, 0.0f}});
  EXPECT_TRUE(bit_equal(skipped, from_packed, r));

  // No maps (all the weight on the neutral): zero detail, valid.
  Image none(r, 4, -1.0f);
  blend_detail(none, {}, r, {});
  EXPECT_TRUE(bit_equal(none, filled(r, {0, 0, 0, 1}), r));

  // dst may be one of the maps.
  Image in_place = packed[1];
  std::vector<ConstImageView> aliased{packed[0], in_place, packed[2]};
  blend_detail(in_place, aliased, r, {w});
  EXPECT_TRUE(bit_equal(in_place, from_packed, r));
}

TEST(BlendDetail, NonFiniteSumsAreInvalidPixels) {
  // A NaN or infinite input, or finite inputs whose weighted sum overflows, give RGBA = 0, in the
  // plain and the regional blend, on the vector path and the gathered tail alike (width 11).
  const Rect r = Rect::from_size(11, 3);
  const float inf = std::numeric_limits<float>::infinity();
  Image a = smooth_normals(r, 0.2), b = smooth_normals(r, 0.9);
  a.pixel(1, 0)[0] = std::numeric_limits<float>::quiet_NaN();
  b.pixel(9, 1)[2] = -inf;  // in the last, partial block
  a.pixel(4, 2)[1] = 3e38f, b.pixel(4, 2)[1] = 3e38f;
  const std::vector<ConstImageView> maps{a, b};
  Image plain(r, 4, -1.0f), regional(r, 4, -1.0f);
  blend_detail(plain, maps, r, {{0.7f, 0.6f}});
  const Image whole = filled(r, {1.0f});
  const std::vector<ConstImageView> masks{whole};
  blend_detail_regions(regional, maps, masks, r, {{{0.7f, 0.6f}}});
  for (const Image* out : {&plain, &regional})
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) {
        const bool bad = (x == 1 && y == 0) || (x == 9 && y == 1) || (x == 4 && y == 2);
        for (int c = 0; c < 4; ++c) {
          const float expected = bad ? 0.0f
                                     : (c < 3 ? 0.7f * a.at(x, y, c) + 0.6f * b.at(x, y, c)
                                              : std::min(a.at(x, y, 3), b.at(x, y, 3)));
          EXPECT_FLOAT_EQ(out->at(x, y, c), expected) << x << "," << y << "," << c;
        }
      }
}

TEST(BlendDetail, ErrorsForBadArguments) {
  const Rect r = Rect::from_size(8, 8);
  std::vector<Image> maps = random_details(r, 2, 3);
  Image out(r, 4);
  EXPECT_EQ(error_kind_of([&] { blend_detail(out, views(maps), r, {{0.5f}}); }),
            ErrorKind::BadInput);
  EXPECT_EQ(error_kind_of([&] {
              blend_detail(out, views(maps), r, {{0.5f, std::nanf("")}});
            }),
            ErrorKind::BadInput);
  std::vector<Image> rgb_only = random_details(r, 1, 3, 3);
  EXPECT_EQ(error_kind_of([&] { blend_detail(out, views(rgb_only), r, {{1.0f}}); }),
            ErrorKind::Processing);
  Image mask = filled(r, {1});
  std::vector<ConstImageView> masks{mask};
  EXPECT_EQ(error_kind_of([&] {
              blend_detail_regions(out, views(maps), masks, r, {{{0.5f, 0.5f}, {1.0f, 0.0f}}});
            }),
            ErrorKind::BadInput);
}

TEST(BlendDetailRegions, MatchesTheFormula) {
  const Rect r = Rect::from_size(45, 13);
  std::vector<Image> maps = random_details(r, 4, 11);
  // Three soft masks summing to 1: partitions of unity from two smooth ramps.
  std::vector<Image> masks;
  masks.push_back(make_image(r, 1, [](int x, int, float* p) { p[0] = float(x) / 44 * 0.6f; }));
  masks.push_back(make_image(r, 1, [](int, int y, float* p) { p[0] = float(y) / 12 * 0.4f; }));
  masks.push_back(make_image(r, 1, [&](int x, int y, float* p) {
    p[0] = 1 - masks[0].at(x, y, 0) - masks[1].at(x, y, 0);
  }));
  const std::vector<std::vector<float>> w{
      {0.5f, 0.5f, 0, 0}, {0, 0.2f, 0.8f, 0}, {0.1f, 0.2f, 0.3f, 0.4f}};
  Image out(r, 4);
  std::vector<ConstImageView> mask_views(masks.begin(), masks.end());
  blend_detail_regions(out, views(maps), mask_views, r, {w});
  EXPECT_LT(region_mask_sum_error(mask_views, r), 1e-6);
  double worst = 0;
  for (int y = 0; y < r.y1; ++y)
    for (int x = 0; x < r.x1; ++x) {
      Eigen::Vector4d want = Eigen::Vector4d::Zero();
      for (std::size_t k = 0; k < 3; ++k) {
        const double m = masks[k].at(x, y, 0);
        double lowest = 1;
        for (std::size_t i = 0; i < 4; ++i) {
          if (w[k][i] == 0) continue;
          for (int c = 0; c < 3; ++c) want[c] += m * w[k][i] * maps[i].at(x, y, c);
          lowest = std::min(lowest, double(maps[i].at(x, y, 3)));
        }
        want[3] += m * lowest;
      }
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(out.at(x, y, c) - want[c]));
    }
  EXPECT_LT(worst, 1e-6);
}

TEST(BlendDetailRegions, OneFullMaskIsThePlainBlend) {
  const Rect r = Rect::from_size(21, 5);
  std::vector<Image> maps = random_details(r, 3, 23);
  const std::vector<float> w{0.25f, 0.0f, 0.75f};
  Image one = filled(r, {1});
  std::vector<ConstImageView> masks{one};
  Image regional(r, 4), plain(r, 4);
  blend_detail_regions(regional, views(maps), masks, r, {{w}});
  blend_detail(plain, views(maps), r, {w});
  EXPECT_TRUE(bit_equal(regional, plain, r));
}

TEST(BlendDetailRegions, SmoothMasksLeaveNoSeam) {
  // Left of x = 64 region 0 weights map P, right of it region 1 weights map Q; the maps are
  // smooth, so any jump between neighbouring pixels comes from the masks.
  const int width = 128, height = 16, ramp_width = 32;
  const Rect r = Rect::from_size(width, height);
  std::vector<Image> maps;
  maps.push_back(make_image(r, 4, [](int x, int y, float* p) {
    p[0] = 0.12f + 0.0004f * float(x), p[1] = 0.03f, p[2] = -0.01f * float(y) / 16, p[3] = 1;
  }));
  maps.push_back(make_image(r, 4, [](int x, int, float* p) {
    p[0] = -0.09f, p[1] = 0.06f - 0.0003f * float(x), p[2] = 0.02f, p[3] = 1;
  }));
  auto smoothstep = [](double t) {
    t = std::clamp(t, 0.0, 1.0);
    return t * t * (3 - 2 * t);
  };
  auto run = [&](bool smooth) {
    std::vector<Image> masks;
    masks.push_back(make_image(r, 1, [&](int x, int, float* p) {
      p[0] = smooth ? float(1 - smoothstep((x + 0.5 - (width / 2 - ramp_width / 2)) / ramp_width))
                    : (x < width / 2 ? 1.0f : 0.0f);
    }));
    masks.push_back(
        make_image(r, 1, [&](int x, int y, float* p) { p[0] = 1 - masks[0].at(x, y, 0); }));
    std::vector<ConstImageView> mv(masks.begin(), masks.end());
    Image out(r, 4);
    blend_detail_regions(out, views(maps), mv, r, {{{1, 0}, {0, 1}}});
    return out;
  };
  auto max_jump = [&](const Image& out) {
    double jump = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x + 1 < width; ++x)
        jump = std::max(jump, (rgb(out, x + 1, y) - rgb(out, x, y)).norm());
    return jump;
  };
  const double hard = max_jump(run(false)), smooth = max_jump(run(true));
  // The step the maps differ by at the boundary, and the largest per-pixel change within a map.
  const double step = (rgb(maps[0], width / 2, 0) - rgb(maps[1], width / 2, 0)).norm();
  const double intrinsic = std::max(max_jump(maps[0]), max_jump(maps[1]));
  // A smoothstep over w pixels has slope at most 1.5/w: the seam's share of the jump.
  const double bound = intrinsic + 1.5 / ramp_width * (step + 0.02);
  std::printf(
      "seam: max neighbour jump %.5f with a hard mask, %.5f with a %d-pixel smooth mask "
      "(step %.4f, within-map %.5f, bound %.5f)\n",
      hard, smooth, ramp_width, step, intrinsic, bound);
  EXPECT_GT(hard, 0.9 * step);
  EXPECT_LT(smooth, bound);
  EXPECT_LT(smooth, 0.1 * hard);
}

TEST(BlendDetailRegions, MaskSumError) {
  const Rect r = Rect::from_size(10, 10);
  Image a = filled(r, {0.5f}), b = filled(r, {0.3f}), zero = filled(r, {0});
  std::vector<ConstImageView> short_of_one{a, b}, none{zero, zero};
  EXPECT_NEAR(region_mask_sum_error(short_of_one, r), 0.2, 1e-6);
  EXPECT_EQ(region_mask_sum_error(none, r), 0.0);  // no region claims these pixels: no error
  EXPECT_EQ(region_mask_sum_error({}, r), 0.0);
}

TEST(BlendDetail, TilesAndThreadsGiveTheWhole) {
  const Rect r{-9, 2, -9 + 203, 2 + 150};
  std::vector<Image> maps = random_details(r, 8, 99);
  const std::vector<float> w{0.1f, 0.2f, 0.05f, 0.15f, 0.0f, 0.2f, 0.1f, 0.2f};
  Image m0 = make_image(
      r, 1, [](int x, int, float* p) { p[0] = float(std::clamp((x + 9) / 203.0, 0.0, 1.0)); });
  Image m1 = make_image(r, 1, [&](int x, int y, float* p) { p[0] = 1 - m0.at(x, y, 0); });
  std::vector<ConstImageView> masks{m0, m1};
  const std::vector<std::vector<float>> rw{w, {0.3f, 0, 0, 0.3f, 0.4f, 0, 0, 0}};
  for (bool regional : {false, true}) {
    SCOPED_TRACE(regional);
    auto blend = [&](Image& dst, const Rect& region) {
      if (regional)
        blend_detail_regions(dst, views(maps), masks, region, {rw});
      else
        blend_detail(dst, views(maps), region, {w});
    };
    Image whole(r, 4), one(r, 4), tiled(r, 4);
    tbb::task_arena(2).execute([&] { blend(whole, r); });
    tbb::task_arena(1).execute([&] { blend(one, r); });
    for (const Rect& t : tiles(r, 13, 31)) blend(tiled, t);  // blocks start at other columns
    EXPECT_TRUE(bit_equal(whole, one, r));
    EXPECT_TRUE(bit_equal(whole, tiled, r));
  }
}

}  // namespace
}  // namespace crease
