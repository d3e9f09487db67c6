// SPDX-License-Identifier: Apache-2.0
// The image difference operations: LDR-ꟻLIP (nodes/image/flip.h), relative RMSE and PSNR
// (nodes/image/image_error.h). Expected ꟻLIP values on uniform images are written out here from
// the paper's formulas (a constant image passes the spatial filters unchanged and has no edges or
// points, so ꟻLIP reduces to the colour term in closed form); the error measures are checked
// against plain double loops.
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "nodes/error.h"
#include "nodes/image/flip.h"
#include "nodes/image/image.h"
#include "nodes/image/image_error.h"
#include "tests/expect_error.h"

namespace crease {
namespace {

using test::error_kind_of;

// --- Images ----------------------------------------------------------------------------------

Image uniform(Rect bounds, double r, double g, double b) {
  Image im(bounds, 3);
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x) {
      im.at(x, y, 0) = float(r);
      im.at(x, y, 1) = float(g);
      im.at(x, y, 2) = float(b);
    }
  return im;
}

// A reproducible value in [0, 1) for (x, y, c, seed).
float hash01(int x, int y, int c, std::uint32_t seed) {
  std::uint32_t h = std::uint32_t(x) * 73856093u ^ std::uint32_t(y) * 19349663u ^
                    std::uint32_t(c) * 83492791u ^ seed * 2654435761u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return float(h & 0xffffffu) / float(0x1000000u);
}

// Smooth gradients, a few hard edges and some noise: every part of the pipeline has work.
Image textured(Rect bounds, std::uint32_t seed, float noise = 0.2f) {
  Image im(bounds, 3);
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x)
      for (int c = 0; c < 3; ++c) {
        float v = 0.3f + 0.3f * std::sin(0.11f * float(x) + 0.7f * float(c)) *
                             std::cos(0.07f * float(y) - 0.3f * float(c));
        if ((x / 9 + y / 7) % 3 == 0) v += 0.25f;
        v += noise * (hash01(x, y, c, seed) - 0.5f);
        im.at(x, y, c) = std::fmin(1.0f, std::fmax(0.0f, v));
      }
  return im;
}

bool same_bits(const Image& a, const Image& b, const Rect& region) {
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x)
      if (a.at(x, y, 0) != b.at(x, y, 0)) return false;
  return true;
}

// --- The colour term from the paper's formulas, written out independently ----------------------

struct Lab {
  double l, a, b;
};

// sRGB-encoded [0, 1] → Hunt-adjusted CIELAB, step by step: the sRGB decoding, the IEC 61966-2-1
// matrix to XYZ with the white the image of RGB (1, 1, 1), CIELAB, then a*, b* scaled by L*/100.
Lab hunt_lab_of_linear(double r, double g, double b) {
  const double x = 0.4124 * r + 0.3576 * g + 0.1805 * b;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
  const double xn = 0.4124 + 0.3576 + 0.1805, yn = 0.2126 + 0.7152 + 0.0722,
               zn = 0.0193 + 0.1192 + 0.9505;
  auto f = [](double t) {
    const double d = 6.0 / 29.0;
    return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
  };
  const double l = 116 * f(y / yn) - 16;
  const double a = 500 * (f(x / xn) - f(y / yn));
  const double bb = 200 * (f(y / yn) - f(z / zn));
  return {l, l * a / 100, l * bb / 100};
}

double decode(double v) {
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

Lab hunt_lab_of_srgb(double r, double g, double b) {
  return hunt_lab_of_linear(decode(r), decode(g), decode(b));
}

double hyab(Lab p, Lab q) {
  return std::fabs(p.l - q.l) + std::sqrt((p.a - q.a) * (p.a - q.a) + (p.b - q.b) * (p.b - q.b));
}

// ΔEc for two uniform sRGB colours (in the gamut, so the clamp after filtering changes nothing).
double expected_uniform_flip(const double ref[3], const double tst[3]) {
  const double c_max =
      std::pow(hyab(hunt_lab_of_linear(0, 1, 0), hunt_lab_of_linear(0, 0, 1)), 0.7);
  const double e = std::pow(
      hyab(hunt_lab_of_srgb(ref[0], ref[1], ref[2]), hunt_lab_of_srgb(tst[0], tst[1], tst[2])),
      0.7);
  const double pc = 0.4, pt = 0.95;
  if (e < pc * c_max) return pt / (pc * c_max) * e;
  return pt + (e - pc * c_max) / (c_max - pc * c_max) * (1 - pt);
}

double flip_of_uniform(const double ref[3], const double tst[3], int x, int y) {
  const Rect b = Rect::from_size(24, 20);
  const Image r = uniform(b, ref[0], ref[1], ref[2]);
  const Image t = uniform(b, tst[0], tst[1], tst[2]);
  Image out(b, 1, -1.0f);
  flip(out, r, t, b);
  return out.at(x, y, 0);
}

// --- ꟻLIP --------------------------------------------------------------------------------------

TEST(Flip, DefaultViewingConditionAndFootprint) {
  // 0.7 m from a 0.7 m wide monitor of 3840 pixels: 3840 · π / 180 pixels per degree.
  EXPECT_NEAR(kFlipDefaultPixelsPerDegree, 67.0206, 1e-4);
  const double ppd = 3840.0 * std::numbers::pi / 180.0;
  const int colour =
      int(std::ceil(3 * std::sqrt(0.04 / (2 * std::numbers::pi * std::numbers::pi)) * ppd));
  const int feature = int(std::ceil(3 * 0.5 * 0.082 * ppd));
  EXPECT_EQ(colour, 10);
  EXPECT_EQ(feature, 9);
  EXPECT_EQ(flip_footprint(), 10);
  FlipOptions wide;
  wide.pixels_per_degree = 200;
  EXPECT_EQ(flip_footprint(wide),
            int(std::ceil(3 * std::sqrt(0.04 / (2 * std::numbers::pi * std::numbers::pi)) * 200)));
}

TEST(Flip, IdenticalImagesGiveZeroEverywhere) {
  const Rect b{5, -3, 45, 31};
  const Image im = textured(b, 1);
  Image out(b, 1, -1.0f);
  flip(out, im, im, b);
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) ASSERT_EQ(out.at(x, y, 0), 0.0f) << x << "," << y;
  EXPECT_EQ(flip_mean(out, b), 0.0);
}

TEST(Flip, UniformPairsMatchTheClosedFormColourTerm) {
  const double pairs[][2][3] = {
      {{0.5, 0.5, 0.5}, {0.6, 0.6, 0.6}},        // lightness only
      {{0.5, 0.5, 0.5}, {0.51, 0.5, 0.5}},       // a small difference, the linear part of the map
      {{0.2, 0.4, 0.6}, {0.25, 0.4, 0.55}},      // hue and lightness
      {{0.8, 0.3, 0.2}, {0.3, 0.7, 0.4}},        // a large difference, past p_c · c_max
      {{0.02, 0.03, 0.01}, {0.04, 0.02, 0.03}},  // dark: the linear segment of the sRGB curve
  };
  for (const auto& p : pairs) {
    const double expected = expected_uniform_flip(p[0], p[1]);
    ASSERT_GT(expected, 0.0);
    for (const auto& xy : {std::pair{12, 10}, std::pair{0, 0}, std::pair{23, 19}})
      EXPECT_NEAR(flip_of_uniform(p[0], p[1], xy.first, xy.second), expected,
                  2e-4 * expected + 1e-6)
          << p[0][0] << " " << p[0][1] << " " << p[0][2] << " vs " << p[1][0] << " " << p[1][1]
          << " " << p[1][2];
  }
}

TEST(Flip, ClosedFormAgreesWithAHandEvaluation) {
  // The same formulas evaluated separately (a short Python session, not this code): grey 0.5
  // against 0.6 differs in lightness only, with ΔL*^0.7 = 4.95336; green against blue gives
  // HyAB 203.3119, so c_max = 203.3119^0.7 = 41.27755; ΔEc = 0.95 · 4.95336 / (0.4 · 41.27755).
  const double grey5[3] = {0.5, 0.5, 0.5}, grey6[3] = {0.6, 0.6, 0.6};
  EXPECT_NEAR(std::pow(hyab(hunt_lab_of_linear(0, 1, 0), hunt_lab_of_linear(0, 0, 1)), 0.7),
              41.27755, 1e-4);
  EXPECT_NEAR(expected_uniform_flip(grey5, grey6), 0.285003, 1e-6);
}

TEST(Flip, GreenAgainstBlueIsTheLargestColourDifference) {
  // c_max is defined as the distance from green to blue, which the remapping sends to 1.
  const double green[3] = {0, 1, 0}, blue[3] = {0, 0, 1};
  EXPECT_NEAR(expected_uniform_flip(green, blue), 1.0, 1e-12);
  EXPECT_NEAR(flip_of_uniform(green, blue, 10, 10), 1.0, 1e-5);
}

TEST(Flip, ColourTermIsSymmetric) {
  const double a[3] = {0.2, 0.4, 0.6}, b[3] = {0.7, 0.35, 0.1};
  EXPECT_EQ(flip_of_uniform(a, b, 3, 4), flip_of_uniform(b, a, 3, 4));
}

TEST(Flip, SwappingTheImagesGivesTheSameMap) {
  // Both terms of the paper's definition are symmetric: the colour term is a distance, and the
  // feature term compares |‖feature(ref)‖ − ‖feature(test)‖|. Checked on images with edges.
  const Rect b = Rect::from_size(40, 30);
  const Image r = textured(b, 2), t = textured(b, 3, 0.4f);
  Image rt(b, 1), tr(b, 1);
  flip(rt, r, t, b);
  flip(tr, t, r, b);
  EXPECT_TRUE(same_bits(rt, tr, b));
}

TEST(Flip, LargerColourChangeGivesALargerValue) {
  const double ref[3] = {0.4, 0.4, 0.4};
  double previous = 0;
  for (int k = 1; k <= 10; ++k) {
    const double tst[3] = {0.4 + 0.05 * k, 0.4, 0.4 - 0.03 * k};
    const double v = flip_of_uniform(ref, tst, 12, 10);
    EXPECT_GT(v, previous) << k;
    previous = v;
  }
  const double grey[3] = {0.5, 0.5, 0.5};
  previous = 0;
  for (int k = 1; k <= 10; ++k) {
    const double tst[3] = {0.5 - 0.05 * k, 0.5 - 0.05 * k, 0.5 - 0.05 * k};
    const double v = flip_of_uniform(grey, tst, 12, 10);
    EXPECT_GT(v, previous) << k;
    previous = v;
  }
}

TEST(Flip, MapIsInTheUnitInterval) {
  const Rect b = Rect::from_size(48, 40);
  // Noise against noise, black against white, and a checkerboard against its inverse.
  std::vector<std::pair<Image, Image>> cases;
  cases.emplace_back(textured(b, 4, 1.0f), textured(b, 5, 1.0f));
  cases.emplace_back(uniform(b, 0, 0, 0), uniform(b, 1, 1, 1));
  Image checker(b, 3), inverse(b, 3);
  for (int y = 0; y < b.y1; ++y)
    for (int x = 0; x < b.x1; ++x)
      for (int c = 0; c < 3; ++c) {
        const float v = float((x + y) % 2);
        checker.at(x, y, c) = v;
        inverse.at(x, y, c) = 1 - v;
      }
  cases.emplace_back(checker, inverse);
  // Values outside [0, 1] are clamped.
  cases.emplace_back(uniform(b, -2, 0.5, 7), uniform(b, 0.3, 3, -1));
  for (const auto& [r, t] : cases) {
    Image out(b, 1, -1.0f);
    flip(out, r, t, b);
    for (int y = 0; y < b.y1; ++y)
      for (int x = 0; x < b.x1; ++x) {
        ASSERT_GE(out.at(x, y, 0), 0.0f);
        ASSERT_LE(out.at(x, y, 0), 1.0f);
      }
  }
}

TEST(Flip, AFireflyIsTheMostVisibleDifference) {
  // One bright pixel on a grey field: the point detector sees it, so the map peaks there.
  const Rect b = Rect::from_size(31, 31);
  const Image r = uniform(b, 0.2, 0.2, 0.2);
  Image t = uniform(b, 0.2, 0.2, 0.2);
  for (int c = 0; c < 3; ++c) t.at(15, 15, c) = 1.0f;
  Image out(b, 1);
  flip(out, r, t, b);
  float peak = -1;
  int px = -1, py = -1;
  for (int y = 0; y < b.y1; ++y)
    for (int x = 0; x < b.x1; ++x)
      if (out.at(x, y, 0) > peak) {
        peak = out.at(x, y, 0);
        px = x;
        py = y;
      }
  EXPECT_EQ(px, 15);
  EXPECT_EQ(py, 15);
  // Far from the firefly the images are the same.
  EXPECT_EQ(out.at(0, 0, 0), 0.0f);
}

TEST(Flip, TilesEqualTheWholeImage) {
  const Rect b{-7, 3, 57, 50};
  const Image r = textured(b, 6), t = textured(b, 7, 0.5f);
  for (double ppd : {kFlipDefaultPixelsPerDegree, 20.0}) {
    FlipOptions options;
    options.pixels_per_degree = ppd;
    Image whole(b, 1);
    flip(whole, r, t, b, options);
    const int fp = flip_footprint(options);
    Image tiled(b, 1, -1.0f);
    for (int y0 = b.y0; y0 < b.y1; y0 += 13)
      for (int x0 = b.x0; x0 < b.x1; x0 += 17) {
        const Rect tile = intersect(Rect{x0, y0, x0 + 17, y0 + 13}, b);
        // A host supplies the inputs over the tile grown by the footprint, clamped to the image.
        const Rect in = intersect(tile.padded(fp), b);
        flip(tiled, r.view().cropped(in), t.view().cropped(in), tile, options);
      }
    EXPECT_TRUE(same_bits(whole, tiled, b)) << ppd;
  }
}

TEST(Flip, SameBitsAtAnyThreadCount) {
  const Rect b = Rect::from_size(70, 60);
  const Image r = textured(b, 8), t = textured(b, 9, 0.5f);
  Image one(b, 1), many(b, 1);
  double mean_one = 0;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    flip(one, r, t, b);
    mean_one = flip_mean(one, b);
  }
  flip(many, r, t, b);
  EXPECT_TRUE(same_bits(one, many, b));
  EXPECT_EQ(flip_mean(many, b), mean_one);
}

TEST(Flip, MeanIsThePlainMeanOfTheMap) {
  const Rect b{2, 1, 30, 25};
  const Image m = textured(b, 10, 1.0f);  // any values: the mean reads channel 0
  const Rect region{4, 3, 27, 22};
  double sum = 0;
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) sum += m.at(x, y, 0);
  EXPECT_NEAR(flip_mean(m, region), sum / double(region.area()), 1e-12);
}

TEST(Flip, RejectsBadArguments) {
  const Rect b = Rect::from_size(8, 8);
  const Image im = uniform(b, 0.5, 0.5, 0.5);
  Image out(b, 1);
  for (double ppd : {0.0, -1.0, 2000.0, std::numeric_limits<double>::quiet_NaN()}) {
    FlipOptions o;
    o.pixels_per_degree = ppd;
    EXPECT_EQ(error_kind_of([&] { flip(out, im, im, b, o); }), ErrorKind::BadInput) << ppd;
  }
  Image grey(b, 1);
  EXPECT_EQ(error_kind_of([&] { flip(out, grey, im, b); }), ErrorKind::Processing);
  EXPECT_EQ(error_kind_of([&] { flip(out, im, im, Rect::from_size(9, 8)); }),
            ErrorKind::Processing);
  EXPECT_EQ(error_kind_of([&] { flip_mean(out, Rect{}); }), ErrorKind::Processing);
}

// --- Relative RMSE, MSE and PSNR ---------------------------------------------------------------

struct PlainSums {
  double weight = 0, error = 0, reference = 0;
};

PlainSums plain_sums(const Image& r, const Image& t, const Rect& region, const Image* mask) {
  PlainSums s;
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) {
      double w = 1;
      if (mask) {
        w = mask->bounds().contains(x, y) ? mask->at(x, y, 0) : 0.0;
        w = w < 0 ? 0 : w > 1 ? 1 : w;
      }
      for (int c = 0; c < 3; ++c) {
        const double d = double(t.at(x, y, c)) - double(r.at(x, y, c));
        s.error += w * d * d;
        s.reference += w * double(r.at(x, y, c)) * double(r.at(x, y, c));
      }
      s.weight += w;
    }
  return s;
}

TEST(ImageError, MatchesPlainLoops) {
  const Rect b{-3, 2, 41, 37};
  Image r = textured(b, 11), t = textured(b, 12, 0.6f);
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x)
      for (int c = 0; c < 3; ++c) r.at(x, y, c) *= 4.0f;  // scene-linear values above 1
  // A mask with values below 0, above 1 and in between, covering part of the region.
  Image mask(Rect{0, 5, 30, 40}, 1);
  for (int y = mask.bounds().y0; y < mask.bounds().y1; ++y)
    for (int x = mask.bounds().x0; x < mask.bounds().x1; ++x)
      mask.at(x, y, 0) = 1.6f * hash01(x, y, 0, 13) - 0.3f;
  const Rect region{-1, 4, 38, 33};
  for (const Image* m : {static_cast<const Image*>(nullptr), static_cast<const Image*>(&mask)}) {
    const ConstImageView mv = m ? m->view() : ConstImageView{};
    const PlainSums s = plain_sums(r, t, region, m);
    const double mse = s.error / (3 * s.weight);
    EXPECT_NEAR(mean_squared_error(r, t, region, mv), mse, 1e-12 * mse);
    EXPECT_NEAR(relative_rmse(r, t, region, mv), std::sqrt(s.error / s.reference), 1e-12);
    EXPECT_NEAR(psnr(r, t, region, mv), 10 * std::log10(1.0 / mse), 1e-9);
    PsnrOptions peak4;
    peak4.peak = 4.0;
    EXPECT_NEAR(psnr(r, t, region, mv, peak4), 10 * std::log10(16.0 / mse), 1e-9);
  }
}

TEST(ImageError, HandComputedValues) {
  // Reference 0.5 everywhere, test 0.6 everywhere: MSE = 0.01, PSNR = 20 dB at peak 1,
  // relative RMSE = 0.1 / 0.5 = 0.2.
  const Rect b = Rect::from_size(5, 4);
  const Image r = uniform(b, 0.5, 0.5, 0.5), t = uniform(b, 0.6, 0.6, 0.6);
  EXPECT_NEAR(mean_squared_error(r, t, b), 0.01, 1e-8);
  EXPECT_NEAR(psnr(r, t, b), 20.0, 1e-5);
  EXPECT_NEAR(relative_rmse(r, t, b), 0.2, 1e-6);
  EXPECT_EQ(psnr(r, r, b), std::numeric_limits<double>::infinity());
  EXPECT_EQ(relative_rmse(r, r, b), 0.0);
  const Image black = uniform(b, 0, 0, 0);
  EXPECT_EQ(relative_rmse(black, black, b), 0.0);
  EXPECT_EQ(relative_rmse(black, t, b), std::numeric_limits<double>::infinity());
}

TEST(ImageError, RelativeRmseIgnoresExposure) {
  const Rect b = Rect::from_size(20, 20);
  const Image r = textured(b, 14), t = textured(b, 15);
  Image r8 = r, t8 = t;
  for (int y = 0; y < b.y1; ++y)
    for (int x = 0; x < b.x1; ++x)
      for (int c = 0; c < 3; ++c) {
        r8.at(x, y, c) *= 8.0f;  // a power of two: exact
        t8.at(x, y, c) *= 8.0f;
      }
  EXPECT_NEAR(relative_rmse(r8, t8, b), relative_rmse(r, t, b), 1e-12);
}

TEST(ImageError, SameResultAtAnyThreadCount) {
  const Rect b = Rect::from_size(300, 200);
  const Image r = textured(b, 16), t = textured(b, 17);
  double one = 0;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = relative_rmse(r, t, b);
  }
  EXPECT_EQ(relative_rmse(r, t, b), one);
}

TEST(ImageError, RejectsBadArguments) {
  const Rect b = Rect::from_size(4, 4);
  const Image r = uniform(b, 0.5, 0.5, 0.5);
  const Image zero_mask(b, 1, 0.0f);
  EXPECT_EQ(error_kind_of([&] { relative_rmse(r, r, b, zero_mask); }), ErrorKind::BadInput);
  EXPECT_EQ(error_kind_of([&] { psnr(r, r, Rect{}); }), ErrorKind::BadInput);
  PsnrOptions bad;
  bad.peak = 0;
  EXPECT_EQ(error_kind_of([&] { psnr(r, r, b, {}, bad); }), ErrorKind::BadInput);
  const Image one_channel(b, 1);
  EXPECT_EQ(error_kind_of([&] { mean_squared_error(one_channel, r, b); }), ErrorKind::Processing);
  EXPECT_EQ(error_kind_of([&] { mean_squared_error(r, r, Rect::from_size(5, 4)); }),
            ErrorKind::Processing);
}

}  // namespace
}  // namespace crease
