// SPDX-License-Identifier: Apache-2.0
// The samplers of renderer/sampling.h against the properties that define them: the (0, k, 2)-net
// of every power-of-two prefix of a pixel's Sobol samples in every dimension pair, the error of a
// smooth integral falling faster than 1/√N (and as 1/√N for independent numbers), no bias, and
// no correlation between neighbouring pixels or between dimensions.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "renderer/sampling.h"

namespace crease::renderer {
namespace {

constexpr double kPi = std::numbers::pi;

/// True when every one of the 2^k boxes of size 2^−a × 2^−(k−a) holds exactly one of the 2^k
/// points, for every a from 0 to k.
bool is_net(const std::vector<Eigen::Vector2f>& points, int k) {
  const int n = 1 << k;
  if (int(points.size()) != n) return false;
  for (int a = 0; a <= k; ++a) {
    std::vector<int> count(std::size_t(n), 0);
    for (const Eigen::Vector2f& p : points) {
      const int i = int(p.x() * float(1 << a)), j = int(p.y() * float(1 << (k - a)));
      ++count[std::size_t(i * (1 << (k - a)) + j)];
    }
    for (int c : count)
      if (c != 1) return false;
  }
  return true;
}

TEST(Sobol, EveryPowerOfTwoPrefixIsANetInEveryDimension) {
  for (int pixel = 0; pixel < 6; ++pixel)
    for (int dimension : {0, 1, 4, 17}) {
      for (int k : {1, 4, 8}) {
        std::vector<Eigen::Vector2f> points;
        for (int i = 0; i < (1 << k); ++i) {
          SampleStream s(3, pixel, 7, i, Sampler::sobol);
          s.set_dimension(dimension);
          points.push_back(s.next2());
        }
        EXPECT_TRUE(is_net(points, k))
            << "pixel " << pixel << " dimension " << dimension << " first 2^" << k;
      }
      // One-number dimensions: the first 2^k values fall one in each interval of 2^−k.
      std::vector<int> count(64, 0);
      for (int i = 0; i < 64; ++i) {
        SampleStream s(3, pixel, 7, i, Sampler::sobol);
        s.set_dimension(dimension);
        ++count[std::size_t(s.next() * 64)];
      }
      for (int c : count) EXPECT_EQ(c, 1) << "pixel " << pixel << " dimension " << dimension;
    }
}

TEST(Sobol, IndependentNumbersAreNotANet) {
  // The control: the same test fails for independent numbers (it can fail).
  std::vector<Eigen::Vector2f> points;
  for (int i = 0; i < 256; ++i) points.push_back(SampleStream(3, 0, 7, i).next2());
  EXPECT_FALSE(is_net(points, 8));
}

/// f(u, v) = e^u sin(πv), whose integral over the unit square is (e − 1) · 2/π.
double smooth(const Eigen::Vector2f& p) {
  return std::exp(p.x()) * std::sin(kPi * p.y());
}
const double kSmoothIntegral = (std::numbers::e - 1) * 2 / kPi;

struct Errors {
  std::vector<double> per_pixel;  ///< estimate − truth
  double rmse = 0, mean = 0;
};

/// The error of the N-sample estimate of `smooth` over a row of `pixels` pixels, dimension 3.
Errors errors(Sampler sampler, int n, int pixels) {
  Errors e;
  for (int x = 0; x < pixels; ++x) {
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      SampleStream s(1, x, 0, i, sampler);
      s.set_dimension(3);
      sum += smooth(s.next2());
    }
    const double d = sum / n - kSmoothIntegral;
    e.per_pixel.push_back(d);
    e.rmse += d * d;
    e.mean += d;
  }
  e.rmse = std::sqrt(e.rmse / pixels);
  e.mean /= pixels;
  return e;
}

TEST(Sobol, ErrorFallsFasterThanOneOverRootN) {
  constexpr int kPixels = 4096;
  const double sobol_16 = errors(Sampler::sobol, 16, kPixels).rmse;
  const double sobol_256 = errors(Sampler::sobol, 256, kPixels).rmse;
  const double independent_16 = errors(Sampler::independent, 16, kPixels).rmse;
  const double independent_256 = errors(Sampler::independent, 256, kPixels).rmse;
  // 16× the samples: 1/√N gives 4× less error; scrambled nets on a smooth integrand
  // N^−1.5 (Owen 1997), 64×.
  std::printf(
      "RMSE at 16 and 256 samples: sobol %.3e %.3e (%.1f×), independent %.3e %.3e (%.1f×)\n",
      sobol_16, sobol_256, sobol_16 / sobol_256, independent_16, independent_256,
      independent_16 / independent_256);
  EXPECT_GT(sobol_16 / sobol_256, 16.0);
  EXPECT_NEAR(independent_16 / independent_256, 4.0, 0.6);
  EXPECT_LT(sobol_16, independent_16 / 2);
}

TEST(Sobol, EstimatesAreUnbiasedAndNeighboursUncorrelated) {
  constexpr int kPixels = 8192;
  for (Sampler sampler : {Sampler::sobol, Sampler::independent})
    for (int n : {1, 3, 16}) {
      const Errors e = errors(sampler, n, kPixels);
      // The mean error over independent pixels: within 4 standard errors of 0.
      EXPECT_NEAR(e.mean, 0, 4 * e.rmse / std::sqrt(double(kPixels)))
          << "sampler " << int(sampler) << ", " << n << " samples";
      // Neighbouring pixels' errors: correlation within 4/√n of 0.
      double xy = 0, xx = 0;
      for (int x = 0; x + 1 < kPixels; ++x) {
        xy += e.per_pixel[std::size_t(x)] * e.per_pixel[std::size_t(x + 1)];
        xx += e.per_pixel[std::size_t(x)] * e.per_pixel[std::size_t(x)];
      }
      EXPECT_LT(std::abs(xy / xx), 4 / std::sqrt(double(kPixels)))
          << "sampler " << int(sampler) << ", " << n << " samples";
    }
}

TEST(Sobol, DimensionsAreIndependentOfOneAnother) {
  // The product of two dimensions' numbers averages to 1/4: a dimension's points are not the
  // next one's (as an unshuffled Sobol sequence's dimension 0 of two pairs would be).
  constexpr int kPixels = 4096, kSamples = 16;
  double sum = 0, sum2 = 0;
  for (int x = 0; x < kPixels; ++x) {
    double estimate = 0;
    for (int i = 0; i < kSamples; ++i) {
      SampleStream s(2, x, 5, i, Sampler::sobol);
      const float a = s.next();
      const float b = s.next();
      estimate += double(a) * b;
    }
    estimate /= kSamples;
    sum += estimate;
    sum2 += estimate * estimate;
  }
  const double mean = sum / kPixels, sd = std::sqrt(sum2 / kPixels - mean * mean);
  EXPECT_NEAR(mean, 0.25, 4 * sd / std::sqrt(double(kPixels)));
  // Were the two the same numbers, the mean would be 1/3.
  EXPECT_LT(mean, 0.3);
}

TEST(SampleStream, IsAFunctionOfItsKeyAndDimension) {
  for (Sampler sampler : {Sampler::sobol, Sampler::independent}) {
    SampleStream a(4, 10, 11, 12, sampler), b(4, 10, 11, 12, sampler);
    for (int i = 0; i < 20; ++i) EXPECT_EQ(a.next(), b.next());
    SampleStream c(4, 10, 11, 12, sampler), d(4, 10, 11, 12, sampler);
    c.next2();
    c.next();
    d.set_dimension(2);
    EXPECT_EQ(c.next(), d.next()) << "set_dimension(2) reads the third dimension";
    // An independent stream neither repeats its parent's numbers nor depends on the sampler's
    // scramble state beyond the key.
    SampleStream e = a.independent(), f = b.independent();
    for (int i = 0; i < 5; ++i) EXPECT_EQ(e.next(), f.next());
  }
}

}  // namespace
}  // namespace crease::renderer
