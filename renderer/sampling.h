// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace crease::renderer {

/// The random numbers of one sample, a pure function of (frame, pixel, sample): the i-th number
/// is a hash of those four integers, so no generator is shared between samples or threads and an
/// image is the same bits whatever the thread count or tiling (README "Determinism").
///
/// The hash is SplitMix64's finaliser (Steele, Lea & Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014) applied to the key folded with the counter, a bijective 64-bit mixer
/// that passes BigCrush on consecutive counters; the top 24 bits give a float in [0, 1).
class SampleStream {
 public:
  // Inline: every camera ray makes one, in the pass bench_render compares with raw Embree.
  SampleStream(int frame, int x, int y, int sample) {
    // Each field goes through the mixer before the next is folded in, so nearby keys (adjacent
    // pixels, consecutive samples) give unrelated streams.
    std::uint64_t k = mix(std::uint64_t(std::uint32_t(frame)) + 0x9e3779b97f4a7c15ULL);
    k = mix(k ^ std::uint64_t(std::uint32_t(x)));
    k = mix(k ^ std::uint64_t(std::uint32_t(y)));
    key_ = mix(k ^ std::uint64_t(std::uint32_t(sample)));
  }
  float next() {
    const std::uint64_t bits = mix(key_ + 0x9e3779b97f4a7c15ULL * ++counter_);
    return float(bits >> 40) * 0x1p-24f;
  }
  Eigen::Vector2f next2() {
    const float a = next();
    return {a, next()};
  }

 private:
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  std::uint64_t key_;
  std::uint64_t counter_ = 0;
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
