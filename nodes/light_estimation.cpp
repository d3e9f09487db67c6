// SPDX-License-Identifier: Apache-2.0
#include "nodes/light_estimation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <numbers>

#include "nodes/silhouette_normals.h"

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

struct ShadingFit {
  double a = 0, b = 0, residual = std::numeric_limits<double>::infinity();
};

// The least-squares a, b of I = a + b·max(0, N·S) for one S; infinite residual unless b > 0.
ShadingFit fit_shading(const std::vector<Observation>& pixels, const Eigen::Vector3d& s) {
  double n = 0, sd = 0, sdd = 0, si = 0, sdi = 0, sii = 0;
  for (const Observation& o : pixels) {
    const double d = std::max(0.0, o.normal.dot(s)), i = o.intensity;
    n += 1, sd += d, sdd += d * d, si += i, sdi += d * i, sii += i * i;
  }
  ShadingFit f;
  const double det = n * sdd - sd * sd;
  if (!(det > 0)) return f;
  f.b = (n * sdi - sd * si) / det;
  f.a = (si - f.b * sd) / n;
  if (f.b > 0) f.residual = sii - f.a * si - f.b * sdi;
  return f;
}

}  // namespace

LightEstimate estimate_light(const ConstImageView& intensity, const ConstImageView& mask,
                             const Rect& region, const LightEstimationOptions& options) {
  require_covers(intensity, region, "estimate_light", "intensity");
  if (mask.empty()) throw_bad_input("estimate_light: needs the object's mask");
  require_covers(mask, region, "estimate_light", "mask");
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

  // Stage 2: the slant θ along that azimuth (negative: the opposite one, should the contour have
  // been fooled) minimising the clamped model's residual on every pixel: shadows need no
  // rejection there, the max(0, ·) predicts them. A 0.5° scan, then golden-section search.
  const auto light_at = [&](double theta) {
    return Eigen::Vector3d(std::sin(theta) * azimuth.x(), std::sin(theta) * azimuth.y(),
                           std::cos(theta));
  };
  const auto residual = [&](double theta) {
    return fit_shading(interior, light_at(theta)).residual;
  };
  const double degree = std::numbers::pi / 180, step = 0.5 * degree, limit = 89 * degree;
  double best = 0, best_residual = residual(0);
  for (double theta = -limit; theta <= limit; theta += step)
    if (double r = residual(theta); r < best_residual) best = theta, best_residual = r;
  const double golden = (std::sqrt(5.0) - 1) / 2;
  double lo = std::max(best - step, -limit), hi = std::min(best + step, limit);
  for (int i = 0; i < 30; ++i) {
    const double m1 = hi - golden * (hi - lo), m2 = lo + golden * (hi - lo);
    if (residual(m1) < residual(m2))
      hi = m2;
    else
      lo = m1;
  }
  const double theta = residual((lo + hi) / 2) < best_residual ? (lo + hi) / 2 : best;
  const ShadingFit fit = fit_shading(interior, light_at(theta));
  if (!std::isfinite(fit.residual))
    throw_bad_input("estimate_light: the image shows no shading to estimate a light from");
  e.light = light_at(theta).cast<float>();
  e.imin = float(fit.a);
  e.imax = float(fit.a + fit.b);
  e.interior_pixels = std::int64_t(interior.size());
  return e;
}

}  // namespace crease
