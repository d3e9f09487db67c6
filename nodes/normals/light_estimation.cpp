// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/light_estimation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Dense>

#include "nodes/normals/silhouette_normals.h"

namespace crease {
namespace {

struct Observation {
  Eigen::Vector3d normal;  ///< assumed normal
  double intensity;
};

// Stage 1: least squares of I = a + Lx·nx + Ly·ny over the outline pixels predicted lit
// (Lx·nx + Ly·ny > 0), refitted after each change of that prediction. Returns (a, Lx, Ly).
Eigen::Vector3d fit_contour(const std::vector<Observation>& outline, int iterations,
                            std::int64_t& used) {
  Eigen::Vector3d solution = Eigen::Vector3d::Zero();
  std::vector<char> lit(outline.size(), 1);
  for (int pass = 0; pass <= iterations; ++pass) {
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    used = 0;
    for (std::size_t i = 0; i < outline.size(); ++i) {
      if (!lit[i]) continue;
      const Eigen::Vector3d row(1, outline[i].normal.x(), outline[i].normal.y());
      normal += row * row.transpose();
      rhs += row * outline[i].intensity;
      ++used;
    }
    if (used < 8) break;
    solution = normal.ldlt().solve(rhs);
    bool changed = false;
    for (std::size_t i = 0; i < outline.size(); ++i) {
      const char now =
          solution[1] * outline[i].normal.x() + solution[2] * outline[i].normal.y() > 0;
      changed |= now != lit[i];
      lit[i] = now;
    }
    if (!changed) break;
  }
  return solution;
}

constexpr int kQuantiles = 200;
// The light is one vector for the whole photo: larger photos are block-averaged to this many
// pixels on their longest side, which bounds the Poisson solve's time and memory.
constexpr int kWorkingSize = 640;
constexpr int kBins = 4096;

// Sums of the normal equations of y ≈ a + b·x, with a weight.
struct LineSums {
  double n = 0, x = 0, xx = 0, y = 0, xy = 0, yy = 0;
  void add(double xi, double yi, double w) {
    n += w, x += w * xi, xx += w * xi * xi, y += w * yi, xy += w * xi * yi, yy += w * yi * yi;
  }
};

struct ShadingFit {
  double a = 0, b = 0, cost = std::numeric_limits<double>::infinity();
};

// The model I = a + b·max(0, N·S) for one S, fitted to reproduce both the pixels and the
// distribution of their intensities: least squares over the pixels (mean square) plus over
// `kQuantiles` matched quantiles of observed and predicted shading (mean square), one (a, b).
// The pixel term alone shrinks b toward 0 where the assumed normals are poor (regression
// dilution) and then drifts to grazing lights; the distribution alone cannot see small slants.
ShadingFit fit_shading(const std::vector<Observation>& pixels,
                       const std::vector<double>& observed_quantiles, const Eigen::Vector3d& s) {
  LineSums sums;
  std::vector<double> histogram(kBins, 0.0);
  const double per_pixel = double(kQuantiles) / double(pixels.size());
  for (const Observation& o : pixels) {
    const double d = std::max(0.0, o.normal.dot(s));
    sums.add(d, o.intensity, per_pixel);
    histogram[std::size_t(std::min(d, 1.0) * (kBins - 1))] += 1;
  }
  // Quantiles of the predicted shading from its histogram (bins of 1/4095, linear within one).
  double below = 0;
  int bin = 0;
  for (int q = 0; q < kQuantiles; ++q) {
    const double rank = (q + 0.5) / kQuantiles * double(pixels.size());
    while (bin < kBins - 1 && below + histogram[std::size_t(bin)] < rank)
      below += histogram[std::size_t(bin++)];
    const double within =
        histogram[std::size_t(bin)] > 0 ? (rank - below) / histogram[std::size_t(bin)] : 0.5;
    sums.add((bin + within) / (kBins - 1), observed_quantiles[std::size_t(q)], 1.0);
  }
  ShadingFit f;
  const double det = sums.n * sums.xx - sums.x * sums.x;
  if (!(det > 0)) return f;
  f.b = (sums.n * sums.xy - sums.x * sums.y) / det;
  f.a = (sums.y - f.b * sums.x) / sums.n;
  if (f.b > 0) f.cost = sums.yy - f.a * sums.y - f.b * sums.xy;
  return f;
}

// The photo and mask in blocks of factor × factor pixels: a block is inside when most of it is,
// with the mean of its finite inside intensities.
struct Reduced {
  Image intensity, mask;
};

Reduced reduce(const ConstImageView& intensity, const ConstImageView& mask, const Rect& region,
               int factor) {
  const Rect small = Rect::from_size((region.width() + factor - 1) / factor,
                                     (region.height() + factor - 1) / factor);
  Reduced r{Image(small, 1), Image(small, 1)};
  for (int by = 0; by < small.y1; ++by)
    for (int bx = 0; bx < small.x1; ++bx) {
      double inside = 0, count = 0, sum = 0, finite = 0;
      for (int y = region.y0 + by * factor; y < std::min(region.y0 + (by + 1) * factor, region.y1);
           ++y)
        for (int x = region.x0 + bx * factor;
             x < std::min(region.x0 + (bx + 1) * factor, region.x1); ++x) {
          count += 1;
          if (!(mask.pixel(x, y)[0] > 0.5f)) continue;
          inside += 1;
          const float v = intensity.pixel(x, y)[0];
          if (std::isfinite(v)) sum += v, finite += 1;
        }
      r.mask.at(bx, by, 0) = inside > 0.5 * count ? 1.0f : 0.0f;
      r.intensity.at(bx, by, 0) =
          finite > 0 ? float(sum / finite) : std::numeric_limits<float>::quiet_NaN();
    }
  return r;
}

LightEstimate estimate(const ConstImageView& intensity, const ConstImageView& mask,
                       const Rect& region, const LightEstimationOptions& options) {
  const Image assumed = silhouette_normals(mask, region);

  const auto in = [&](int x, int y) { return region.contains(x, y) && mask.pixel(x, y)[0] > 0.5f; };
  std::vector<Observation> outline, interior;
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) {
      if (!in(x, y)) continue;
      const double i = intensity.pixel(x, y)[0];
      if (!std::isfinite(i)) continue;
      const float* n = assumed.pixel(x, y);
      const Eigen::Vector3d normal(n[0], n[1], n[2]);
      interior.push_back({normal, i});
      const bool on_border =
          x == region.x0 || y == region.y0 || x == region.x1 - 1 || y == region.y1 - 1;
      const bool edge = !in(x - 1, y) || !in(x + 1, y) || !in(x, y - 1) || !in(x, y + 1);
      const double planar = std::hypot(normal.x(), normal.y());
      // At the occluding contour the normal is the outline's outward normal, in the image plane.
      if (edge && !on_border && planar > 0)
        outline.push_back({Eigen::Vector3d(normal.x() / planar, normal.y() / planar, 0), i});
    }
  if (outline.size() < 8) throw_bad_input("estimate_light: the mask has no usable outline");

  LightEstimate e;
  const Eigen::Vector3d contour = fit_contour(outline, options.iterations, e.contour_pixels);
  Eigen::Vector2d azimuth(contour[1], contour[2]);
  azimuth = azimuth.norm() > 0 ? Eigen::Vector2d(azimuth.normalized()) : Eigen::Vector2d(1, 0);

  // Stage 2: the slant θ along that azimuth whose shading model best reproduces the interior
  // (fit_shading): shadows need no rejection there, the max(0, ·) predicts them. A 0.5° scan,
  // then golden-section search around the best step.
  std::vector<double> sorted;
  for (const Observation& o : interior) sorted.push_back(o.intensity);
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> observed_quantiles;
  for (int q = 0; q < kQuantiles; ++q)
    observed_quantiles.push_back(
        sorted[std::size_t((q + 0.5) / kQuantiles * double(sorted.size()))]);
  const auto light_at = [&](double theta) {
    return Eigen::Vector3d(std::sin(theta) * azimuth.x(), std::sin(theta) * azimuth.y(),
                           std::cos(theta));
  };
  const auto cost = [&](double theta) {
    return fit_shading(interior, observed_quantiles, light_at(theta)).cost;
  };
  const double degree = std::numbers::pi / 180, step = 0.5 * degree, limit = 89 * degree;
  double best = 0, best_cost = cost(0);
  for (int i = 1; i * step <= limit; ++i)
    if (double c = cost(i * step); c < best_cost) best = i * step, best_cost = c;
  const double golden = (std::sqrt(5.0) - 1) / 2;
  double lo = std::max(best - step, 0.0), hi = std::min(best + step, limit);
  for (int i = 0; i < 24; ++i) {
    const double m1 = hi - golden * (hi - lo), m2 = lo + golden * (hi - lo);
    if (cost(m1) < cost(m2))
      hi = m2;
    else
      lo = m1;
  }
  const double theta = cost((lo + hi) / 2) < best_cost ? (lo + hi) / 2 : best;
  const ShadingFit fit = fit_shading(interior, observed_quantiles, light_at(theta));
  if (!std::isfinite(fit.cost))
    throw_bad_input("estimate_light: the image shows no shading to estimate a light from");
  e.light = light_at(theta).cast<float>();
  e.imin = float(fit.a);
  e.imax = float(fit.a + fit.b);
  e.interior_pixels = std::int64_t(interior.size());
  return e;
}

}  // namespace

LightEstimate estimate_light(const ConstImageView& intensity, const ConstImageView& mask,
                             const Rect& region, const LightEstimationOptions& options) {
  require_covers(intensity, region, "estimate_light", "intensity");
  if (mask.empty()) throw_bad_input("estimate_light: needs the object's mask");
  require_covers(mask, region, "estimate_light", "mask");
  Image shading;
  if (!options.albedo.empty()) {
    require_covers(options.albedo, region, "estimate_light", "albedo");
    shading = Image(region, 1);
    for (int y = region.y0; y < region.y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float a = options.albedo.pixel(x, y)[0];
        shading.at(x, y, 0) =
            a > 0 ? intensity.pixel(x, y)[0] / a : std::numeric_limits<float>::quiet_NaN();
      }
  }
  const ConstImageView seen = shading.empty() ? intensity : ConstImageView(shading);
  const int longest = std::max(region.width(), region.height());
  if (longest <= kWorkingSize) return estimate(seen, mask, region, options);
  const Reduced r = reduce(seen, mask, region, (longest + kWorkingSize - 1) / kWorkingSize);
  return estimate(r.intensity, r.mask, r.intensity.bounds(), options);
}

}  // namespace crease
