// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/photometric_stereo.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "nodes/image/parallel.h"

namespace crease {

namespace {

constexpr const char* kOp = "photometric_stereo";

struct PreparedLight {
  Eigen::Vector3d direction;  // unit
  double inverse[3];          // 1 / intensity per channel
  double inverse_grey;        // 1 / mean intensity, for one-channel photos
};

std::string bounds_text(const Rect& r) {
  return fmt::format("[{},{})x[{},{})", r.x0, r.x1, r.y0, r.y1);
}

std::vector<PreparedLight> prepare_lights(std::span<const PhotometricLight> lights) {
  std::vector<PreparedLight> prepared;
  for (std::size_t k = 0; k < lights.size(); ++k) {
    const PhotometricLight& l = lights[k];
    Eigen::Vector3d d = l.direction.cast<double>();
    if (!d.allFinite())
      throw_bad_input(fmt::format("{}: light {} has a direction that is not finite ({}, {}, {})",
                                  kOp, k + 1, d.x(), d.y(), d.z()));
    if (!(d.norm() > 0))
      throw_bad_input(fmt::format("{}: light {} has a zero direction vector", kOp, k + 1));
    Eigen::Vector3d e = l.intensity.cast<double>();
    if (!e.allFinite() || !(e.minCoeff() > 0))
      throw_bad_input(fmt::format(
          "{}: light {} has intensity ({}, {}, {}); every component must be positive and finite",
          kOp, k + 1, e.x(), e.y(), e.z()));
    PreparedLight p;
    p.direction = d.normalized();
    for (int c = 0; c < 3; ++c) p.inverse[c] = 1.0 / e[c];
    p.inverse_grey = 3.0 / e.sum();
    prepared.push_back(p);
  }
  return prepared;
}

void validate(const ImageView& normals, const ImageView& albedo,
              std::span<const ConstImageView> images, std::size_t light_count,
              const ConstImageView& mask, const Rect& region,
              const PhotometricStereoOptions& options) {
  if (images.size() < 3)
    throw_bad_input(fmt::format("{}: needs at least 3 photos, got {}", kOp, images.size()));
  if (light_count != images.size())
    throw_bad_input(fmt::format("{}: {} photos but {} lights; give one light per photo", kOp,
                                images.size(), light_count));
  const ConstImageView& first = images[0];
  if (first.channels() != 1 && first.channels() != 3)
    throw_bad_input(fmt::format("{}: photo 1 has {} channels; photos must have 1 (grey) or 3 (RGB)",
                                kOp, first.channels()));
  for (std::size_t k = 1; k < images.size(); ++k) {
    if (images[k].bounds() != first.bounds())
      throw_bad_input(
          fmt::format("{}: photo {} covers {} but photo 1 covers {}; the photos must "
                      "be the same size",
                      kOp, k + 1, bounds_text(images[k].bounds()), bounds_text(first.bounds())));
    if (images[k].channels() != first.channels())
      throw_bad_input(fmt::format("{}: photo {} has {} channel(s) but photo 1 has {}", kOp, k + 1,
                                  images[k].channels(), first.channels()));
  }
  if (options.min_inliers < 3)
    throw_bad_input(fmt::format("{}: min_inliers is {}; a normal and an albedo need at least 3",
                                kOp, options.min_inliers));
  if (!(options.dark_fraction >= 0 && options.bright_fraction >= 0 &&
        options.dark_fraction + options.bright_fraction < 1))
    throw_bad_input(
        fmt::format("{}: dark_fraction {} and bright_fraction {} must be at least 0 "
                    "and leave some photos between them",
                    kOp, options.dark_fraction, options.bright_fraction));
  if (options.robust_iterations < 0 || !(options.tukey_c > 0))
    throw_bad_input(
        fmt::format("{}: robust_iterations ({}) must be at least 0 and tukey_c ({}) "
                    "positive",
                    kOp, options.robust_iterations, options.tukey_c));
  if (std::isnan(options.shadow_level) || std::isnan(options.saturation_level))
    throw_bad_input(fmt::format("{}: shadow_level and saturation_level must be numbers", kOp));
  if (!(options.min_conditioning >= 0 && options.min_conditioning < 1))
    throw_bad_input(
        fmt::format("{}: min_conditioning {} must lie in [0, 1)", kOp, options.min_conditioning));
  require_covers(normals, region, kOp, "normals");
  if (normals.channels() < 4) throw_processing(fmt::format("{}: normals need 4 channels", kOp));
  if (!albedo.empty()) {
    require_covers(albedo, region, kOp, "albedo");
    if (albedo.channels() < 3) throw_processing(fmt::format("{}: albedo needs 3 channels", kOp));
  }
  // The photos agree with each other, so a region outside them is the caller's mistake.
  require_covers(first, region, kOp, "first photo");
  // A mask of another size than the photos is the user's.
  if (!mask.empty() && !mask.bounds().contains(region))
    throw_bad_input(fmt::format("{}: the mask covers {}, not the region {}", kOp,
                                bounds_text(mask.bounds()), bounds_text(region)));
}

double conditioning(const Eigen::Matrix3d& a) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(a, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d& l = eig.eigenvalues();  // ascending
  return l[2] > 0 ? l[0] / l[2] : 0.0;
}

/// One pixel's screened observations, light-normalised, in light order, and the state of its
/// fit. Sized once per band of rows for the largest count, so pixels allocate nothing.
struct Observations {
  explicit Observations(std::size_t lights)
      : light(lights), grey(lights), colour(3 * lights), weight(lights), predicted(lights) {
    keys.reserve(lights);
    scratch.reserve(lights);
  }
  std::size_t count = 0;
  std::vector<int> light;         // the light of each observation
  std::vector<double> grey;       // I / e, the mean over channels
  std::vector<double> colour;     // I_c / e_c, three per observation (grey photos: repeated)
  std::vector<double> weight;     // in the current fit
  std::vector<double> predicted;  // b·L of the current fit
  std::vector<std::pair<double, int>> keys;
  std::vector<double> scratch;
};

class Solver {
 public:
  Solver(std::span<const PreparedLight> lights, const PhotometricStereoOptions& options)
      : lights_(lights), options_(options) {}

  /// Solves b = ρN from the weighted observations; false when too few carry weight, the system
  /// is ill-conditioned or the result is not finite.
  bool solve(const Observations& f, Eigen::Vector3d& b) const {
    // The six distinct entries of the symmetric Σ w L Lᵀ, accumulated in light order.
    double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0, rx = 0, ry = 0, rz = 0;
    int used = 0;
    for (std::size_t i = 0; i < f.count; ++i) {
      double w = f.weight[i];
      if (!(w > 0)) continue;
      const Eigen::Vector3d& l = lights_[std::size_t(f.light[i])].direction;
      double wx = w * l.x(), wy = w * l.y(), wz = w * l.z();
      xx += wx * l.x();
      xy += wx * l.y();
      xz += wx * l.z();
      yy += wy * l.y();
      yz += wy * l.z();
      zz += wz * l.z();
      rx += wx * f.grey[i];
      ry += wy * f.grey[i];
      rz += wz * f.grey[i];
      ++used;
    }
    if (used < options_.min_inliers) return false;
    Eigen::Matrix3d a;
    a << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    if (!(conditioning(a) >= options_.min_conditioning)) return false;
    b = a.llt().solve(Eigen::Vector3d(rx, ry, rz));
    return b.allFinite() && b.norm() > 0;
  }

  /// Weights 1 for the observations between the dark and bright rank cut-offs, 0 elsewhere.
  /// Ranks are by (value, light index), a total order, so the kept set is the same whatever
  /// order the selection visits them in.
  void trim(Observations& f) const {
    const std::size_t n = f.count;
    auto lo = std::size_t(std::floor(double(n) * options_.dark_fraction));
    auto hi = std::size_t(std::floor(double(n) * options_.bright_fraction));
    // With few photos the fractions would leave too few to fit: trim less, the larger cut first.
    const auto needed = std::size_t(options_.min_inliers);
    while (lo + hi > 0 && n < lo + hi + needed) --(lo >= hi && lo > 0 ? lo : hi);
    std::fill_n(f.weight.begin(), n, n < lo + hi + needed ? 0.0 : 1.0);
    if (lo + hi == 0 || n < lo + hi + needed) return;
    f.keys.clear();
    for (std::size_t i = 0; i < n; ++i) f.keys.emplace_back(f.grey[i], f.light[i]);
    auto low = f.keys.begin() + std::ptrdiff_t(lo), high = f.keys.end() - std::ptrdiff_t(hi + 1);
    std::nth_element(f.keys.begin(), low, f.keys.end());
    std::nth_element(low + 1, high, f.keys.end());  // leaves *low in place
    for (std::size_t i = 0; i < n; ++i) {
      std::pair<double, int> key(f.grey[i], f.light[i]);
      if (key < *low || key > *high) f.weight[i] = 0.0;
    }
  }

  /// Tukey biweight on the residuals of the observations `b` predicts to be lit
  /// (Beaton & Tukey 1974); the scale is the normalised median absolute residual among them.
  void reweight(Observations& f, const Eigen::Vector3d& b) const {
    const std::size_t n = f.count;
    f.scratch.clear();
    for (std::size_t i = 0; i < n; ++i) {
      f.predicted[i] = b.dot(lights_[std::size_t(f.light[i])].direction);
      if (f.predicted[i] > 0) f.scratch.push_back(std::abs(f.grey[i] - f.predicted[i]));
    }
    std::fill_n(f.weight.begin(), n, 0.0);
    if (f.scratch.empty()) return;
    auto mid = f.scratch.begin() + std::ptrdiff_t(f.scratch.size() / 2);
    std::nth_element(f.scratch.begin(), mid, f.scratch.end());
    // Float photos round to ~6e-8 of their value; a floor well above that keeps the rounding of
    // noiseless renders from passing for outliers when most residuals are exactly zero.
    double sigma = std::max(1.4826 * *mid, 1e-6 * b.norm());
    double inverse_cut = 1.0 / (options_.tukey_c * sigma);
    for (std::size_t i = 0; i < n; ++i) {
      if (!(f.predicted[i] > 0)) continue;
      double u = (f.grey[i] - f.predicted[i]) * inverse_cut;
      if (std::abs(u) < 1) f.weight[i] = (1 - u * u) * (1 - u * u);
    }
  }

  /// The per-channel albedo of the final fit: least squares of I_c/e_c against N·L_k.
  void albedo(const Observations& f, const Eigen::Vector3d& n, double rho[3]) const {
    double num[3] = {0, 0, 0}, den = 0;
    for (std::size_t i = 0; i < f.count; ++i) {
      double w = f.weight[i];
      if (!(w > 0)) continue;
      double s = n.dot(lights_[std::size_t(f.light[i])].direction);
      for (int c = 0; c < 3; ++c) num[c] += w * f.colour[3 * i + std::size_t(c)] * s;
      den += w * s * s;
    }
    for (int c = 0; c < 3; ++c) rho[c] = den > 0 ? num[c] / den : 0.0;
  }

 private:
  std::span<const PreparedLight> lights_;
  const PhotometricStereoOptions& options_;
};

}  // namespace

void photometric_stereo(const ImageView& normals, const ImageView& albedo,
                        std::span<const ConstImageView> images,
                        std::span<const PhotometricLight> lights, const ConstImageView& mask,
                        const Rect& region, const PhotometricStereoOptions& options) {
  validate(normals, albedo, images, lights.size(), mask, region, options);
  const std::vector<PreparedLight> prepared = prepare_lights(lights);
  {
    Eigen::Matrix3d all = Eigen::Matrix3d::Zero();
    for (const PreparedLight& l : prepared) all.noalias() += l.direction * l.direction.transpose();
    if (!(conditioning(all) >= options.min_conditioning))
      throw_bad_input(
          fmt::format("{}: the {} light directions do not span three dimensions "
                      "(they lie in or near one plane), so no normal can be solved",
                      kOp, prepared.size()));
  }
  const bool grey_photos = images[0].channels() == 1;
  const double saturation = options.saturation_level;
  const double shadow = options.shadow_level;
  const Solver solver(prepared, options);

  // Keeps the observations that are finite, unclipped and above the shadow level.
  auto screen = [&](Observations& f, const float* values) {
    f.count = 0;
    const int step = grey_photos ? 1 : 3;
    for (std::size_t k = 0; k < prepared.size(); ++k, values += step) {
      const PreparedLight& l = prepared[k];
      double o[3];
      bool usable = true;
      if (grey_photos) {
        usable = std::isfinite(values[0]) && values[0] < saturation;
        o[0] = o[1] = o[2] = double(values[0]) * l.inverse_grey;
      } else {
        for (int c = 0; c < 3; ++c) {
          usable = usable && std::isfinite(values[c]) && values[c] < saturation;
          o[c] = double(values[c]) * l.inverse[c];
        }
      }
      double grey = (o[0] + o[1] + o[2]) / 3.0;
      if (!usable || !(grey > shadow)) continue;
      f.light[f.count] = int(k);
      f.grey[f.count] = grey;
      for (int c = 0; c < 3; ++c) f.colour[3 * f.count + std::size_t(c)] = o[c];
      ++f.count;
    }
  };
  // The trimmed fit, then the reweighted ones; false when any of them fails.
  auto fit = [&](Observations& f, float* out_n, float* out_a) {
    Eigen::Vector3d b;
    solver.trim(f);
    bool ok = solver.solve(f, b);
    for (int it = 0; ok && it < options.robust_iterations; ++it) {
      solver.reweight(f, b);
      ok = solver.solve(f, b);
    }
    if (!ok) return false;
    Eigen::Vector3d n = b.normalized();
    for (int c = 0; c < 3; ++c) out_n[c] = float(n[c]);
    out_n[3] = 1.0f;
    if (out_a) {
      double rho[3];
      solver.albedo(f, n, rho);
      for (int c = 0; c < 3; ++c) out_a[c] = float(rho[c]);
    }
    return true;
  };

  // Photos are read a run of pixels at a time, each photo's run in one sweep into a pixel-major
  // buffer: a pixel's 96 values otherwise come from 96 distant places in memory.
  constexpr int kRun = 64;
  const std::size_t k_count = images.size();
  const int channels = images[0].channels();
  parallel_rows(region, [&](int y0, int y1) {
    Observations f(k_count);
    std::vector<float> run(std::size_t(kRun) * k_count * std::size_t(channels));
    for (int y = y0; y < y1; ++y)
      for (int x0 = region.x0; x0 < region.x1; x0 += kRun) {
        const int x1 = std::min(region.x1, x0 + kRun);
        for (std::size_t k = 0; k < k_count; ++k)
          for (int x = x0; x < x1; ++x) {
            const float* v = images[k].pixel(x, y);
            float* to = &run[(std::size_t(x - x0) * k_count + k) * std::size_t(channels)];
            for (int c = 0; c < channels; ++c) to[c] = v[c];
          }
        for (int x = x0; x < x1; ++x) {
          float* out_n = normals.pixel(x, y);
          float* out_a = albedo.empty() ? nullptr : albedo.pixel(x, y);
          if (mask.empty() || mask.pixel(x, y)[0] > 0.5f) {
            screen(f, &run[std::size_t(x - x0) * k_count * std::size_t(channels)]);
            if (fit(f, out_n, out_a)) continue;
          }
          for (int c = 0; c < 4; ++c) out_n[c] = 0.0f;
          if (out_a)
            for (int c = 0; c < 3; ++c) out_a[c] = 0.0f;
        }
      }
  });
}

}  // namespace crease
