// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cassert>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace crease::renderer {

/// How a pixel's samples draw their numbers (SCENE.json `"sampler"`).
enum class Sampler {
  /// Owen-scrambled Sobol points, shuffled per pixel and per dimension pair (Burley, "Practical
  /// Hash-based Owen Scrambling", JCGT 2020): within a pixel, each pair of dimensions of the
  /// first 2^k samples is a (0, k, 2)-net (every 2^−a × 2^−b box with a + b = k holds one
  /// point), so a smooth integrand's error falls faster than 1/√N; across pixels and pairs the
  /// scrambles and shuffles are independent, so the error is not correlated between them.
  sobol,
  /// Independent uniform numbers: the error falls as 1/√N.
  independent,
};

/// The random numbers of one sample, a pure function of (sampler, frame, pixel, sample), so no
/// generator is shared between samples or threads and an image is the same bits whatever the
/// thread count or tiling (docs/conventions.md, "Determinism").
///
/// A stream is read one *dimension* at a time: next() takes one number, next2() a pair, and
/// each call moves to the next dimension. set_dimension() jumps to a given one, so that a
/// number's meaning (a bounce's light sample, its BSDF sample) is at the same dimension in
/// every sample of a pixel, whatever the path did before; independent() gives a stream for
/// uses whose count varies (a subsurface walk's steps).
///
/// Sobol: dimension d of sample i is the Sobol point of index π_d(i) in Sobol dimensions 0 and 1
/// (the van der Corput sequence and its (0, 2)-sequence partner), each coordinate then Owen
/// scrambled; π_d is itself an Owen scramble of the index (Burley's nested uniform shuffle), and
/// every scramble is the Laine–Karras hash permutation of the reversed bits seeded from
/// (frame, pixel, d). The shuffle maps the first 2^k indices onto an aligned block of 2^k Sobol
/// indices, which is again a (0, k, 2)-net, so any power-of-two prefix of a pixel's samples
/// keeps the net property.
///
/// Independent: dimension d is SplitMix64's finaliser (Steele, Lea & Flood, "Fast splittable
/// pseudorandom number generators", OOPSLA 2014) of the key (frame, pixel, sample) folded with
/// d, a bijective 64-bit mixer that passes BigCrush on consecutive counters; its top 24 bits are
/// a number in [0, 1), and a pair takes its bits 63–40 and 39–16.
class SampleStream {
 public:
  // Inline: every camera ray makes one, in the pass bench_render compares with raw Embree.
  SampleStream(int frame, int x, int y, int sample, Sampler sampler = Sampler::independent)
      : index_(sampler == Sampler::sobol ? std::uint32_t(sample) : kIndependent) {
    // Each field goes through the mixer before the next is folded in, so nearby keys (adjacent
    // pixels, consecutive samples) give unrelated streams. Sobol seeds leave the sample out:
    // a pixel's samples share their scrambles, which is what makes them a net.
    std::uint64_t k = mix(std::uint64_t(std::uint32_t(frame)) + 0x9e3779b97f4a7c15ULL);
    k = mix(k ^ std::uint64_t(std::uint32_t(x)));
    k = mix(k ^ std::uint64_t(std::uint32_t(y)));
    key_ = sampler == Sampler::sobol ? k : mix(k ^ std::uint64_t(std::uint32_t(sample)));
    assert(sampler == Sampler::independent || index_ != kIndependent);
  }
  float next() {
    if (index_ == kIndependent) return unit(mix(key_ + kGolden * ++counter_) >> 32);
    // owen(reverse(i)) = reverse(laine_karras(i)): the two reversals between cancel.
    const std::uint64_t seed = mix(key_ + kGolden * ++counter_);
    const std::uint32_t i = owen(index_, std::uint32_t(seed));
    return unit(reverse_bits(laine_karras(i, std::uint32_t(seed >> 32))));
  }
  Eigen::Vector2f next2() {
    if (index_ == kIndependent) {
      // Two disjoint 24-bit fields of one mixed word: a pair is one dimension here too.
      const std::uint64_t bits = mix(key_ + kGolden * ++counter_);
      return {float(bits >> 40) * 0x1p-24f, float((bits >> 16) & 0xffffffu) * 0x1p-24f};
    }
    const std::uint64_t seed = mix(key_ + kGolden * ++counter_);
    const std::uint32_t i = owen(index_, std::uint32_t(seed));  // the shuffled index
    const std::uint64_t seed2 = mix(seed);
    return {unit(reverse_bits(laine_karras(i, std::uint32_t(seed >> 32)))),
            unit(owen(sobol1(i), std::uint32_t(seed2)))};
  }
  /// The next call reads dimension `d` (≥ 0; the stream starts at 0).
  void set_dimension(int d) { counter_ = std::uint32_t(d); }
  /// Independent numbers for this sample from its current dimension on, whatever the sampler:
  /// for a use whose count of numbers varies from sample to sample.
  SampleStream independent() const {
    SampleStream s = *this;
    s.index_ = kIndependent;
    s.key_ = mix(mix(key_ ^ index_) + kGolden * (std::uint64_t(counter_) + 1));
    s.counter_ = 0;
    return s;
  }

 private:
  static constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// The top 24 bits of a 32-bit fraction as a float in [0, 1).
  static float unit(std::uint64_t bits32) { return float(std::uint32_t(bits32) >> 8) * 0x1p-24f; }
  static std::uint32_t reverse_bits(std::uint32_t v) {
    v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
    v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
    v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
    v = ((v >> 8) & 0x00ff00ffu) | ((v & 0x00ff00ffu) << 8);
    return (v >> 16) | (v << 16);
  }
  /// Sobol dimension 1 as a 32-bit fraction: column k of its generator matrix is row k of
  /// Pascal's triangle mod 2, v_0 = 2^31 and v_k = v_(k−1) ⊕ (v_(k−1) >> 1). Linear over GF(2), so
  /// the index is taken a byte at a time through tables of the columns' XORs.
  static std::uint32_t sobol1(std::uint32_t i) {
    const auto& t = sobol1_tables();
    return t[0][i & 0xffu] ^ t[1][(i >> 8) & 0xffu] ^ t[2][(i >> 16) & 0xffu] ^ t[3][i >> 24];
  }
  using Sobol1Tables = std::array<std::array<std::uint32_t, 256>, 4>;
  static const Sobol1Tables& sobol1_tables() {
    static constexpr Sobol1Tables tables = [] {
      std::array<std::uint32_t, 32> column{};
      column[0] = 1u << 31;
      for (int k = 1; k < 32; ++k)
        column[std::size_t(k)] = column[std::size_t(k - 1)] ^ (column[std::size_t(k - 1)] >> 1);
      Sobol1Tables t{};
      for (std::size_t b = 0; b < 4; ++b)
        for (std::uint32_t v = 0; v < 256; ++v)
          for (std::size_t k = 0; k < 8; ++k)
            if (v & (1u << k)) t[b][v] ^= column[8 * b + k];
      return t;
    }();
    return tables;
  }
  /// The Laine–Karras permutation in Burley's improved form: each bit of x is changed by a hash
  /// of the bits below it (and the seed).
  static std::uint32_t laine_karras(std::uint32_t x, std::uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
  }
  /// An Owen scramble of the 32-bit fraction `x` (bit 31 its first binary digit): laine_karras()
  /// on the reversed bits, so that each digit is changed by a hash of the digits before it.
  static std::uint32_t owen(std::uint32_t x, std::uint32_t seed) {
    return reverse_bits(laine_karras(reverse_bits(x), seed));
  }

  /// The sample's index for Sobol; kIndependent for independent numbers (a sample index is
  /// below 2^20), so that a stream is 16 bytes, as every camera sample carries one.
  static constexpr std::uint32_t kIndependent = 0xffffffffu;
  std::uint64_t key_;
  std::uint32_t index_;
  std::uint32_t counter_ = 0;
};

/// Cosine-weighted direction about +z (Malley's method on Shirley & Chiu's concentric disk,
/// 1997): pdf cos θ / π.
Eigen::Vector3f cosine_hemisphere(const Eigen::Vector2f& u);
/// Uniform direction on the unit sphere: pdf 1 / (4π).
Eigen::Vector3f uniform_sphere(const Eigen::Vector2f& u);
/// Uniform direction in the cone of half-angle θ_max about +z (cos_max = cos θ_max):
/// pdf 1 / (2π (1 − cos_max)).
Eigen::Vector3f uniform_cone(const Eigen::Vector2f& u, float cos_max);

/// Veach's power heuristic with β = 2 (Veach 1997, §9.2.4) for one sample of each of two
/// strategies: f² / (f² + g²), where f and g are the two pdfs (times their sample counts).
inline float power_heuristic(float f, float g) {
  const float f2 = f * f, g2 = g * g;
  return f2 > 0 ? f2 / (f2 + g2) : 0.0f;
}

/// An orthonormal basis with `n` as z (Duff et al., "Building an orthonormal basis, revisited",
/// JCGT 2017): continuous except where n = −z.
void orthonormal_basis(const Eigen::Vector3f& n, Eigen::Vector3f& t, Eigen::Vector3f& b);

/// A piecewise-constant density on [0, 1) with one step per weight: sampling inverts the CDF.
class Distribution1D {
 public:
  /// Weights ≥ 0; all zero makes a uniform density.
  explicit Distribution1D(std::vector<float> weights);
  int size() const { return int(weights_.size()); }
  /// A point x in [0, 1) with density pdf(x), and its step `index`.
  float sample(float u, float& pdf, int& index) const;
  /// The density of step `index` (constant over it).
  float pdf(int index) const { return float(weights_[std::size_t(index)] / mean_); }

 private:
  std::vector<double> weights_, cdf_;
  double mean_ = 1;
};

/// A piecewise-constant density on [0, 1)² over a grid of weights (rows top first, as image
/// rows): the marginal density of the row, then the conditional of the column.
class Distribution2D {
 public:
  Distribution2D(const std::vector<float>& weights, int width, int height);
  /// A point (x right, y down) in [0, 1)² with density `pdf`.
  Eigen::Vector2f sample(const Eigen::Vector2f& u, float& pdf) const;
  float pdf(const Eigen::Vector2f& p) const;

 private:
  int width_, height_;
  std::vector<Distribution1D> rows_;
  Distribution1D marginal_;
};

}  // namespace crease::renderer
