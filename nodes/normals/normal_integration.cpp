// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/normal_integration.h"

#include <vector>

#include <Eigen/SparseCore>

#include "nodes/image/parallel.h"
#include "nodes/normals/integrability.h"
#include "nodes/normals/pixel_domain.h"
#include "nodes/normals/sparse_spd_solve.h"

namespace crease {

namespace {

bool masked_in(const ConstImageView& mask, int x, int y) {
  return mask.empty() || (mask.bounds().contains(x, y) && mask.pixel(x, y)[0] > 0.5f);
}

bool valid_normal(const float* n, int channels) {
  return (channels < 4 || n[3] > 0.5f) && std::isfinite(n[0]) && std::isfinite(n[1]) &&
         std::isfinite(n[2]) && n[2] > 0.0f;
}

}  // namespace

void integrate_normals(const ImageView& heights, const ConstImageView& normals,
                       const ConstImageView& mask, const Rect& region,
                       const NormalIntegrationOptions& options) {
  require_covers(heights, region, "integrate_normals", "heights");
  require_covers(normals, region, "integrate_normals", "normals");
  if (!mask.empty()) require_covers(mask, region, "integrate_normals", "mask");
  if (normals.channels() < 3) throw_processing("integrate_normals: normals need three channels");

  const PixelDomain domain(region, [&](int x, int y) {
    return masked_in(mask, x, y) && valid_normal(normals.pixel(x, y), normals.channels());
  });
  const int n = domain.size();

  std::vector<Eigen::Vector3d> unit(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const float* v = normals.pixel(domain.pixels()[k].x, domain.pixels()[k].y);
    unit[k] = Eigen::Vector3d(v[0], v[1], v[2]).normalized();
  }
  // Heights are defined up to a constant per component: pinning one pixel of each makes the
  // system definite without changing the other heights relative to it.
  int components = 0;
  const std::vector<int> label = domain.components(components);
  std::vector<bool> pinned(std::size_t(components), false);
  Eigen::VectorXd pin = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k)
    if (!pinned[label[k]]) {
      pinned[label[k]] = true;
      pin[k] = 1.0;
    }
  Eigen::SparseMatrix<double> a;
  Eigen::VectorXd b;
  integrability_system(domain, unit, 1.0, {}, pin, Eigen::VectorXd::Zero(n), a, b);

  Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  SparseSpdSolver(options.max_iterations).solve(a, b, z, options.max_iterations, options.tolerance);

  std::vector<double> sum(std::size_t(components), 0.0);
  std::vector<int> count(std::size_t(components), 0);
  for (int k = 0; k < n; ++k) {
    sum[label[k]] += z[k];
    ++count[label[k]];
  }
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        int k = domain.index(x, y);
        float* h = heights.pixel(x, y);
        h[0] = k < 0 ? 0.0f : float(z[k] - sum[label[k]] / count[label[k]]);
        if (heights.channels() > 1) h[1] = k < 0 ? 0.0f : 1.0f;
      }
  });
}

void normals_from_heights(const ImageView& normals, const ConstImageView& heights,
                          const ConstImageView& mask, const Rect& region) {
  require_covers(normals, region, "normals_from_heights", "normals");
  require_covers(heights, region, "normals_from_heights", "heights");
  if (!mask.empty()) require_covers(mask, region, "normals_from_heights", "mask");
  if (normals.channels() < 4)
    throw_processing("normals_from_heights: the normal map needs four channels");

  auto valid = [&](int x, int y) {
    if (!heights.bounds().contains(x, y) || !masked_in(mask, x, y)) return false;
    const float* h = heights.pixel(x, y);
    return std::isfinite(h[0]) && (heights.channels() < 2 || h[1] > 0.5f);
  };
  auto z = [&](int x, int y) { return double(heights.pixel(x, y)[0]); };
  // A derivative from the neighbours at −1 and +1 along an axis: central when both exist.
  auto derivative = [](bool has_minus, bool has_plus, double minus, double centre, double plus,
                       double& out) {
    if (has_minus && has_plus)
      out = 0.5 * (plus - minus);
    else if (has_plus)
      out = plus - centre;
    else if (has_minus)
      out = centre - minus;
    else
      return false;
    return true;
  };
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        float* out = normals.pixel(x, y);
        out[0] = out[1] = out[2] = out[3] = 0.0f;
        if (!valid(x, y)) continue;
        bool l = valid(x - 1, y), r = valid(x + 1, y), u = valid(x, y - 1), d = valid(x, y + 1);
        double zx = 0, zy = 0, c = z(x, y);
        // Camera y runs up, toward the row above: "plus" is row − 1.
        if (!derivative(l, r, l ? z(x - 1, y) : 0, c, r ? z(x + 1, y) : 0, zx) ||
            !derivative(d, u, d ? z(x, y + 1) : 0, c, u ? z(x, y - 1) : 0, zy))
          continue;
        Eigen::Vector3d nv = normal_from_gradient(zx, zy);
        out[0] = float(nv.x());
        out[1] = float(nv.y());
        out[2] = float(nv.z());
        out[3] = 1.0f;
      }
  });
}

}  // namespace crease
