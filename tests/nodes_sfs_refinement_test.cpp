// SPDX-License-Identifier: Apache-2.0
// Normal integration, its inverse, and the shape-from-shading refinement, on analytic surfaces.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "nodes/angular_error.h"
#include "nodes/image.h"
#include "nodes/lambertian.h"
#include "nodes/normal_integration.h"
#include "nodes/sfs_refinement.h"
#include "nodes/sphere_quadratic.h"

namespace crease {
namespace {

using Vec3 = Eigen::Vector3d;

/// An analytic surface: its height z(x, y) in pixels over camera coordinates (x right, y up) and
/// its gradient, and the pixels it covers.
struct Surface {
  std::function<double(double, double)> z;
  std::function<Eigen::Vector2d(double, double)> gradient;
  std::function<bool(double, double)> inside = [](double, double) { return true; };
};

// Pixel (col, row) has its centre at camera x = col, y = −row.
Image true_normals(const Surface& s, const Rect& r) {
  Image n(r, 4, 0.0f);
  for (int row = r.y0; row < r.y1; ++row)
    for (int col = r.x0; col < r.x1; ++col) {
      if (!s.inside(col, -row)) continue;
      Eigen::Vector2d g = s.gradient(col, -row);
      Vec3 v = normal_from_gradient(g.x(), g.y());
      for (int c = 0; c < 3; ++c) n.at(col, row, c) = float(v[c]);
      n.at(col, row, 3) = 1.0f;
    }
  return n;
}

// A sphere of radius R centred at camera (cx, cy), cut where its slope reaches max_slant.
Surface sphere(double cx, double cy, double radius, double max_slant_deg) {
  const double rmax = radius * std::sin(max_slant_deg * M_PI / 180);
  return {
      [=](double x, double y) {
        double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
        return std::sqrt(radius * radius - d2);
      },
      [=](double x, double y) {
        double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
        double h = std::sqrt(radius * radius - d2);
        return Eigen::Vector2d(-(x - cx) / h, -(y - cy) / h);
      },
      [=](double x, double y) { return (x - cx) * (x - cx) + (y - cy) * (y - cy) < rmax * rmax; }};
}

// Wrinkles: z = A sin(kx) sin(ky) on top of a gentle dome, a field of saddles and bumps.
Surface wrinkles(double amplitude, double wavelength) {
  const double k = 2 * M_PI / wavelength;
  return {[=](double x, double y) {
            return amplitude * std::sin(k * x) * std::sin(k * y) - 0.002 * (x * x + y * y);
          },
          [=](double x, double y) {
            return Eigen::Vector2d(amplitude * k * std::cos(k * x) * std::sin(k * y) - 0.004 * x,
                                   amplitude * k * std::sin(k * x) * std::cos(k * y) - 0.004 * y);
          }};
}

Surface plane(double zx, double zy) {
  return {[=](double x, double y) { return zx * x + zy * y; },
          [=](double, double) { return Eigen::Vector2d(zx, zy); }};
}

// --- integration and differentiation -----------------------------------------------------------

TEST(NormalIntegration, PlaneIsReproducedExactlyWithTheDocumentedSigns) {
  const Rect r = Rect::from_size(24, 20);
  // Facing right and up: heights fall to the right (∂z/∂x = −n_x/n_z) and rise down the rows.
  Image n = true_normals(plane(-0.5, -0.25), r);
  Image h(r, 2);
  integrate_normals(h, n, {}, r);
  for (int y = 0; y < r.y1; ++y)
    for (int x = 0; x + 1 < r.x1; ++x) EXPECT_NEAR(h.at(x + 1, y, 0) - h.at(x, y, 0), -0.5, 1e-4);
  for (int y = 0; y + 1 < r.y1; ++y)
    for (int x = 0; x < r.x1; ++x) EXPECT_NEAR(h.at(x, y + 1, 0) - h.at(x, y, 0), 0.25, 1e-4);
  Image back(r, 4);
  normals_from_heights(back, h, {}, r);
  EXPECT_LT(angular_error(back, n, r).max_deg, 0.01);
}

TEST(NormalIntegration, SphereRoundTripWithinTolerance) {
  // Radius 40 px up to 70° of slant: the midpoint equations and central differences are both
  // second order, so the round trip is exact to a fraction of a degree except at the cut edge,
  // where the differences become one-sided.
  const Rect r = Rect::from_size(96, 96);
  const Surface s = sphere(48, -48, 40, 70);
  Image n = true_normals(s, r);
  Image h(r, 2);
  integrate_normals(h, n, {}, r);
  Image back(r, 4);
  normals_from_heights(back, h, {}, r);
  AngularErrorStats e = angular_error(back, n, r);
  EXPECT_EQ(e.pixels, angular_error(n, n, r).pixels);
  EXPECT_LT(e.mean_deg, 0.2);     // measured 0.13
  EXPECT_LT(e.median_deg, 0.05);  // measured 0.025
  // Heights equal the sphere's up to the constant that the mean fixes.
  double offset = 0, count = 0;
  for (int y = 0; y < r.y1; ++y)
    for (int x = 0; x < r.x1; ++x)
      if (h.at(x, y, 1) > 0.5f) {
        offset += s.z(x, -y) - h.at(x, y, 0);
        ++count;
      }
  offset /= count;
  double worst = 0;
  for (int y = 0; y < r.y1; ++y)
    for (int x = 0; x < r.x1; ++x)
      if (h.at(x, y, 1) > 0.5f)
        worst = std::max(worst, std::abs(h.at(x, y, 0) + offset - s.z(x, -y)));
  // Exact on a sphere, up to rounding: its normals are radial, so the mean of two is
  // perpendicular to the chord between the two surface points, which is what each edge's
  // equation says.
  EXPECT_LT(worst, 1e-3);
}

TEST(NormalIntegration, WrinklesOnAnArbitraryMaskRoundTrip) {
  // A ring-shaped mask (a hole in the middle) with two separate pieces: each integrates alone.
  const Rect r = Rect::from_size(80, 64);
  Surface s = wrinkles(2.0, 24);
  Image n = true_normals(s, r);
  Image mask(r, 1, 0.0f);
  for (int y = 0; y < r.y1; ++y)
    for (int x = 0; x < r.x1; ++x) {
      double d = std::hypot(x - 30.0, y - 32.0);
      bool ring = d > 8 && d < 28, island = x >= 66 && x < 76 && y >= 10 && y < 50;
      mask.at(x, y, 0) = ring || island ? 1.0f : 0.0f;
    }
  Image h(r, 2);
  integrate_normals(h, n, mask, r);
  Image back(r, 4);
  normals_from_heights(back, h, mask, r);
  AngularErrorStats e = angular_error(back, n, r, mask);
  EXPECT_GT(e.pixels, 1000);
  // Slopes up to 0.52 on a 24-pixel wavelength: second-order errors of (kh)²/6 ≈ 1% of the
  // slope, and one-sided differences along the ring's edges. Measured 0.48.
  EXPECT_LT(e.mean_deg, 0.7);
  // Outside the mask: no height; each piece has mean height 0.
  double ring_sum = 0, island_sum = 0;
  for (int y = 0; y < r.y1; ++y)
    for (int x = 0; x < r.x1; ++x) {
      if (mask.at(x, y, 0) < 0.5f) {
        EXPECT_EQ(h.at(x, y, 1), 0.0f);
        EXPECT_EQ(back.at(x, y, 3), 0.0f);
      } else {
        (x >= 66 ? island_sum : ring_sum) += h.at(x, y, 0);
      }
    }
  EXPECT_NEAR(ring_sum, 0, 1e-2);
  EXPECT_NEAR(island_sum, 0, 1e-2);
}

TEST(NormalIntegration, NormalsFromHeightsMatchOnTiles) {
  const Rect r = Rect::from_size(40, 30);
  Image n = true_normals(wrinkles(1.5, 16), r);
  Image h(r, 2);
  integrate_normals(h, n, {}, r);
  Image whole(r, 4), tiled(r, 4);
  normals_from_heights(whole, h, {}, r);
  normals_from_heights(tiled, h, {}, Rect{0, 0, 17, 30});
  normals_from_heights(tiled, h, {}, Rect{17, 0, 40, 13});
  normals_from_heights(tiled, h, {}, Rect{17, 13, 40, 30});
  EXPECT_EQ(std::memcmp(whole.data(), tiled.data(), sizeof(float) * 4 * r.area()), 0);
}
}  // namespace
}  // namespace crease
