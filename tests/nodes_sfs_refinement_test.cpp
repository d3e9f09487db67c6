// SPDX-License-Identifier: Apache-2.0
// Normal integration, its inverse, and the shape-from-shading refinement, on analytic surfaces.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "evaluation/angular_error.h"
#include "evaluation/lambertian.h"
#include "nodes/image/image.h"
#include "nodes/normals/normal_integration.h"
#include "nodes/normals/shape_from_shading_refinement.h"
#include "nodes/normals/sparse_spd_solve.h"
#include "nodes/normals/sphere_quadratic.h"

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

// Wrinkles: parallel sinusoidal furrows (amplitude A, wavelength L, at 29° to the x axis) on a
// dome centred at camera (cx, cy), like furrows on a forehead.
Surface wrinkles(double amplitude, double wavelength, double cx, double cy) {
  const double k = 2 * M_PI / wavelength, ca = std::cos(0.5), sa = std::sin(0.5), dome = 0.004;
  return {[=](double x, double y) {
            double u = x - cx, v = y - cy;
            return amplitude * std::sin(k * (ca * u + sa * v)) - dome * (u * u + v * v);
          },
          [=](double x, double y) {
            double u = x - cx, v = y - cy, c = amplitude * k * std::cos(k * (ca * u + sa * v));
            return Eigen::Vector2d(c * ca - 2 * dome * u, c * sa - 2 * dome * v);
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
  Surface s = wrinkles(1.0, 16, 40, -32);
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
  // Furrow slopes up to 0.39 on a 16-pixel wavelength, on a dome: second-order errors of about
  // (kh)²/6 ≈ 2.6% of the furrow slope, and one-sided differences along the ring's edges.
  EXPECT_LT(e.mean_deg, 0.7);  // measured 0.49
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
  Image n = true_normals(wrinkles(1.0, 12, 20, -15), r);
  Image h(r, 2);
  integrate_normals(h, n, {}, r);
  Image whole(r, 4), tiled(r, 4);
  normals_from_heights(whole, h, {}, r);
  normals_from_heights(tiled, h, {}, Rect{0, 0, 17, 30});
  normals_from_heights(tiled, h, {}, Rect{17, 0, 40, 13});
  normals_from_heights(tiled, h, {}, Rect{17, 13, 40, 30});
  EXPECT_EQ(std::memcmp(whole.data(), tiled.data(), sizeof(float) * 4 * r.area()), 0);
}
// --- the quadratic on the sphere ---------------------------------------------------------------

TEST(SphereQuadratic, BeatsEveryPointOfADenseSampling) {
  std::uint64_t seed = 7;
  auto uniform = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(seed >> 11) / double(1ULL << 53) * 2 - 1;
  };
  auto f = [](const Eigen::Matrix3d& m, const Vec3& c, const Vec3& n) {
    return n.dot(m * n) - 2 * c.dot(n);
  };
  for (int trial = 0; trial < 40; ++trial) {
    Eigen::Matrix3d a;
    for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = uniform();
    Eigen::Matrix3d m =
        a * a.transpose() + (trial % 3 == 0 ? -1.5 : 0.0) * Eigen::Matrix3d::Identity();
    Vec3 c(uniform(), uniform(), uniform());
    if (trial % 5 == 0) {  // the hard case: c orthogonal to the lowest eigenvector
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
      c -= c.dot(eig.eigenvectors().col(0)) * eig.eigenvectors().col(0);
    }
    const Vec3 n = minimise_quadratic_on_sphere(m, c);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    double best = 1e300;
    for (int i = 0; i < 200; ++i)
      for (int j = 0; j <= 100; ++j) {
        double phi = 2 * M_PI * i / 200, theta = M_PI * j / 100;
        Vec3 p(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
        best = std::min(best, f(m, c, p));
      }
    EXPECT_LE(f(m, c, n), best + 1e-12) << "trial " << trial;
    // A start guess, near the minimum or not, changes the search only: the same minimum.
    for (const Vec3& guess : {Vec3((n + Vec3(0.02, -0.01, 0.015)).normalized()),
                              Vec3(Vec3(c.y(), -c.x(), 1).normalized()), Vec3(-n)}) {
      const Vec3 g = minimise_quadratic_on_sphere(m, c, &guess);
      EXPECT_NEAR(g.norm(), 1.0, 1e-12);
      EXPECT_NEAR(f(m, c, g), f(m, c, n), 1e-12 * (1 + std::abs(f(m, c, n)))) << "trial " << trial;
    }
  }
}

// A 13-point system on a 24 × 20 grid like the prior refinement's (a weighted squared Laplacian,
// a weighted gradient term and a small diagonal), its weights changing between solves.
Eigen::SparseMatrix<double> grid_system(int w, int h, std::uint64_t seed) {
  auto uniform = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(seed >> 11) / double(1ULL << 53);
  };
  const int n = w * h;
  Eigen::SparseMatrix<double> d(n, n), l(n, n), g(n, n);
  std::vector<Eigen::Triplet<double>> lt, gt;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int k = y * w + x;
      const double weight = 0.1 + uniform();
      if (x + 1 < w) {
        gt.emplace_back(k, k, -weight);
        gt.emplace_back(k, k + 1, weight);
      }
      for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}})
        if (x + dx >= 0 && x + dx < w && y + dy >= 0 && y + dy < h) {
          lt.emplace_back(k, k, -1.0);
          lt.emplace_back(k, (y + dy) * w + x + dx, 1.0);
        }
    }
  l.setFromTriplets(lt.begin(), lt.end());
  g.setFromTriplets(gt.begin(), gt.end());
  d.setIdentity();
  return Eigen::SparseMatrix<double>(0.01 * l.transpose() * l + g.transpose() * g + 1e-3 * d);
}

TEST(SparseSpdSolve, BothPreconditionersReachTheDenseSolutionAndNeverRaiseTheQuadratic) {
  for (SpdPreconditioner kind :
       {SpdPreconditioner::kEarlierExactFactor, SpdPreconditioner::kIncompleteFactor}) {
    SparseSpdSolver solver(0, kind);
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const Eigen::SparseMatrix<double> a = grid_system(24, 20, seed);
      Eigen::VectorXd b(a.rows());
      for (int k = 0; k < b.size(); ++k) b[k] = std::sin(0.37 * k + double(seed));
      const Eigen::VectorXd truth = Eigen::MatrixXd(a).llt().solve(b);
      auto quadratic = [&](const Eigen::VectorXd& x) { return 0.5 * x.dot(a * x) - b.dot(x); };
      // A start, then a few steps from it: the quadratic never rises.
      Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
      solver.solve(a, b, x, 3, 1e-12);
      EXPECT_LT(quadratic(x), quadratic(Eigen::VectorXd::Zero(b.size())));
      const double after_three = quadratic(x);
      const int steps = solver.solve(a, b, x, 500, 1e-10);
      EXPECT_LE(quadratic(x), after_three);
      EXPECT_LE((a * x - b).norm(), 1e-10 * b.norm())
          << "seed " << seed << ", " << steps << " steps";
      EXPECT_LE((x - truth).norm(), 1e-6 * truth.norm()) << "seed " << seed;
    }
  }
}

// --- the refinement ----------------------------------------------------------------------------

const Vec3 kFrontal(0, 0, 1);
const Vec3 kOblique = Vec3(0.35, 0.35, 0.87).normalized();

Image render(const Image& normals, const Vec3& light) {
  Image image(normals.bounds(), 1);
  LambertianOptions o;
  o.light = light.cast<float>();
  render_lambertian(image, normals, normals.bounds(), o);
  return image;
}

Image mask_of(const Image& normals) {
  Image m(normals.bounds(), 1);
  const Rect& r = normals.bounds();
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) m.at(x, y, 0) = normals.at(x, y, 3);
  return m;
}

// The closed-form estimate with the minus sign (exact for a sphere under frontal light):
// N = C·S − sqrt(1 − C²)·G/|G|, C = I (albedo 1, no ambient), G = ∇I − (∇I·S)S, ∇I by central
// differences in the y-up frame, one-sided at the mask's edge.
Image formula_estimate(const Image& image, const Image& mask, const Vec3& s) {
  const Rect& r = image.bounds();
  Image n(r, 4, 0.0f);
  auto in = [&](int x, int y) { return r.contains(x, y) && mask.at(x, y, 0) > 0.5f; };
  auto d = [&](int xm, int ym, int xp, int yp, int x, int y) {
    bool m = in(xm, ym), p = in(xp, yp);
    double c = image.at(x, y, 0);
    if (m && p) return 0.5 * (image.at(xp, yp, 0) - image.at(xm, ym, 0));
    if (p) return image.at(xp, yp, 0) - c;
    if (m) return c - image.at(xm, ym, 0);
    return 0.0;
  };
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      double c = image.at(x, y, 0);
      if (!in(x, y) || !(c > 0)) continue;
      Vec3 grad(d(x - 1, y, x + 1, y, x, y), d(x, y + 1, x, y - 1, x, y), 0);
      Vec3 g = grad - grad.dot(s) * s;
      if (!(g.norm() > 0)) continue;
      c = std::min(c, 1.0);
      Vec3 v = c * s - std::sqrt(1 - c * c) * g.normalized();
      for (int k = 0; k < 3; ++k) n.at(x, y, k) = float(v[k]);
      n.at(x, y, 3) = 1.0f;
    }
  return n;
}

// The true normals with a smooth tilt error (up to ~12°) and noise (σ ≈ 3°), renormalised.
Image perturbed(const Image& truth) {
  const Rect& r = truth.bounds();
  Image n(r, 4, 0.0f);
  std::uint64_t seed = 99;
  auto noise = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double(seed >> 11) / double(1ULL << 53) - 0.5) * 0.1;
  };
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      if (truth.at(x, y, 3) < 0.5f) continue;
      Vec3 v(truth.at(x, y, 0), truth.at(x, y, 1), truth.at(x, y, 2));
      v += Vec3(0.15 * std::sin(x / 13.0) + noise(), 0.12 * std::cos(y / 11.0) + noise(), noise());
      v.normalize();
      for (int k = 0; k < 3; ++k) n.at(x, y, k) = float(v[k]);
      n.at(x, y, 3) = 1.0f;
    }
  return n;
}

struct Case {
  const char* name;
  Image truth;
};

std::vector<Case> analytic_cases() {
  std::vector<Case> cases;
  cases.push_back({"sphere", true_normals(sphere(48, -48, 40, 75), Rect::from_size(96, 96))});
  cases.push_back({"wrinkles", true_normals(wrinkles(0.6, 20, 40, -40), Rect::from_size(80, 80))});
  cases.push_back({"plane", true_normals(plane(0.3, -0.2), Rect::from_size(48, 48))});
  return cases;
}

// Mean angular errors of the start and of its refinement, on the pixels valid in both.
struct Outcome {
  double before, after;
  std::vector<SfsRefinementProgress> progress;
};

Outcome refine(const Image& truth, const Image& start, const Vec3& light,
               SfsRefinementOptions o = {}) {
  const Rect& r = truth.bounds();
  Image image = render(truth, light);
  o.light = light;
  Outcome out;
  o.progress = [&](const SfsRefinementProgress& p) { out.progress.push_back(p); };
  Image refined(r, 4);
  refine_shape_from_shading(refined, start, image, mask_of(truth), r, o);
  Image both(r, 1, 0.0f);
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      both.at(x, y, 0) = start.at(x, y, 3) > 0.5f && refined.at(x, y, 3) > 0.5f ? 1.0f : 0.0f;
  out.before = angular_error(start, truth, r, both).mean_deg;
  out.after = angular_error(refined, truth, r, both).mean_deg;
  return out;
}

TEST(SfsRefinement, ReducesTheErrorOfPerturbedNormals) {
  for (const Case& c : analytic_cases())
    for (const Vec3& light : {kFrontal, kOblique}) {
      Outcome o = refine(c.truth, perturbed(c.truth), light);
      // Measured ratios 0.26 to 0.64 (at the default 120 iterations): the
      // perturbation's smooth part is nearly integrable, so only the brightness can see it.
      EXPECT_LT(o.after, 0.8 * o.before) << c.name << ", light z " << light.z();
    }
}

TEST(SfsRefinement, NeverWorsensTheFormula) {
  // On a plane the image is uniform and the formula has no gradient to work with, so it gives
  // no normals: the sphere and the wrinkles only. (Measured at 120 iterations: sphere
  // 0.07° → 0.01° frontal, 0.11° → 0.02° oblique; wrinkles 13.6° → 9.7° and 31.5° → 16.3°.)
  for (const Case& c : analytic_cases()) {
    if (std::string(c.name) == "plane") continue;
    for (const Vec3& light : {kFrontal, kOblique}) {
      Image start = formula_estimate(render(c.truth, light), mask_of(c.truth), light);
      Outcome o = refine(c.truth, start, light);
      EXPECT_LE(o.after, o.before) << c.name << ", light z " << light.z();
    }
  }
}

TEST(SfsRefinement, ObjectiveNeverRisesAndBrightnessImproves) {
  for (const Case& c : analytic_cases())
    for (const Vec3& light : {kFrontal, kOblique}) {
      const Image start = perturbed(c.truth);
      SfsRefinementOptions options;
      options.coarsest_pixels = 400;  // two or three levels on these small images
      Outcome o = refine(c.truth, start, light, options);
      ASSERT_GE(o.progress.size(), 2u);
      EXPECT_GE(o.progress.front().level, 1);
      EXPECT_EQ(o.progress.back().level, 0);
      for (std::size_t i = 1; i < o.progress.size(); ++i) {
        if (o.progress[i].iteration == 0) continue;  // a new stage (or run) starts
        EXPECT_LE(o.progress[i].energy, o.progress[i - 1].energy * (1 + 1e-12))
            << c.name << " level " << o.progress[i].level << " iteration "
            << o.progress[i].iteration;
      }
      // The perturbed normals' own brightness error, against the refined one.
      const Image image = render(c.truth, light), rendered = render(start, light);
      double sum = 0;
      long count = 0;
      for (int y = 0; y < image.bounds().y1; ++y)
        for (int x = 0; x < image.bounds().x1; ++x)
          if (c.truth.at(x, y, 3) > 0.5f && image.at(x, y, 0) > 0) {
            double d = rendered.at(x, y, 0) - image.at(x, y, 0);
            sum += d * d;
            ++count;
          }
      // Measured ratios 0.002 to 0.09 at 120 iterations (0.2 to 0.55 with earlier versions of
      // the refinement; the bound stays where those passed).
      EXPECT_LT(o.progress.back().brightness_rms, 0.75 * std::sqrt(sum / count)) << c.name;
    }
}

// The normals mirrored about S: the same brightness, the opposite tilt (concave for convex).
Image mirrored(const Image& normals, const Vec3& light) {
  const Vec3 s = light.normalized();
  Image out = normals;
  const Rect& r = normals.bounds();
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      float* p = out.pixel(x, y);
      const Vec3 n(p[0], p[1], p[2]);
      const Vec3 m = 2 * n.dot(s) * s - n;
      for (int c = 0; c < 3; ++c) p[c] = float(m[c]);
    }
  return out;
}

TEST(SfsRefinement, TheOutlineTellsAConvexSphereFromAConcaveStart) {
  // Under a frontal light a bowl and a dome give the same photo, and both are integrable: only
  // the outline, where a dome turns away from the camera, tells them apart.
  const Image truth = true_normals(sphere(48, -48, 40, 89), Rect::from_size(96, 96));
  const Image start = mirrored(truth, kFrontal);
  SfsRefinementOptions o;
  o.coarsest_pixels = 400;
  const Outcome without = refine(truth, start, kFrontal, o);
  o.contour = 1.0;
  const Outcome with = refine(truth, start, kFrontal, o);
  // Measured: the start 89.8° from the truth, 89.8° refined without the term (the bowl is a
  // minimum too), 58.3° with it: the outline turns the dome's rim, and the turn spreads inward
  // only as far as the coarse levels' iterations carry it.
  EXPECT_GT(without.after, 85.0);
  EXPECT_LT(with.after, 70.0);
}

TEST(SfsRefinement, SameBitsForOneAndTwoThreads) {
  // The wrinkles fill their image; the sphere has an outline for the contour term.
  for (const Image& truth : {true_normals(wrinkles(0.6, 20, 40, -40), Rect::from_size(80, 80)),
                             true_normals(sphere(48, -48, 40, 75), Rect::from_size(96, 96))}) {
    const Image image = render(truth, kOblique), start = perturbed(truth), mask = mask_of(truth);
    SfsRefinementOptions o;
    o.light = kOblique;
    o.coarsest_pixels = 400;  // through the pyramid too
    o.contour = 1.0;
    auto run = [&](int threads) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      Image out(truth.bounds(), 4);
      refine_shape_from_shading(out, start, image, mask, truth.bounds(), o);
      return out;
    };
    const Image one = run(1), two = run(2);
    EXPECT_EQ(std::memcmp(one.data(), two.data(), sizeof(float) * 4 * truth.bounds().area()), 0);
  }
}

// The same pixels at another origin: a file's data window and a compositor's rows number the
// same photo differently (by an odd offset here, which moves every pyramid level's pixel pairs).
Image moved(const Image& image, int dx, int dy) {
  const Rect& r = image.bounds();
  Image out(Rect{r.x0 + dx, r.y0 + dy, r.x1 + dx, r.y1 + dy}, image.channels());
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      for (int c = 0; c < image.channels(); ++c) out.at(x + dx, y + dy, c) = image.at(x, y, c);
  return out;
}

TEST(SfsRefinement, SameBitsWhereverTheRegionLies) {
  const Image truth = true_normals(sphere(48, -48, 40, 75), Rect::from_size(96, 96));
  const Image image = render(truth, kOblique), start = perturbed(truth), mask = mask_of(truth);
  SfsRefinementOptions o;
  o.light = kOblique;
  o.coarsest_pixels = 400;
  o.contour = 1.0;
  o.iterations = 20;
  Image here(truth.bounds(), 4);
  refine_shape_from_shading(here, start, image, mask, truth.bounds(), o);
  for (const auto& [dx, dy] : {std::pair{-7, 5}, std::pair{3, -1}}) {
    const Image m_image = moved(image, dx, dy), m_start = moved(start, dx, dy),
                m_mask = moved(mask, dx, dy);
    Image there(m_image.bounds(), 4);
    refine_shape_from_shading(there, m_start, m_image, m_mask, m_image.bounds(), o);
    EXPECT_EQ(std::memcmp(here.data(), there.data(), sizeof(float) * 4 * truth.bounds().area()), 0)
        << "moved by " << dx << ", " << dy;
  }
}

TEST(SfsRefinement, WritesTheDomainInsideTheRegionOnly) {
  const Rect r = Rect::from_size(96, 96);
  const Image truth = true_normals(sphere(48, -48, 40, 75), r);
  const Image image = render(truth, kFrontal);
  Image start = perturbed(truth), mask = mask_of(truth);
  for (int y = 0; y < 96; ++y) {
    start.at(10 + y / 2, y, 3) = 0.0f;  // invalid initial normals along a line
    mask.at(60, y, 0) = 0.0f;           // and a masked-out column
  }
  const Rect region{8, 4, 90, 92};
  Image out(r, 4, -7.0f);
  refine_shape_from_shading(out, start, image, mask, region, {});
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const float* p = out.pixel(x, y);
      if (!region.contains(x, y)) {
        EXPECT_EQ(p[0], -7.0f);
        EXPECT_EQ(p[3], -7.0f);
        continue;
      }
      const bool domain = start.at(x, y, 3) > 0.5f && mask.at(x, y, 0) > 0.5f;
      EXPECT_EQ(p[3], domain ? 1.0f : 0.0f) << x << "," << y;
      if (domain) {
        EXPECT_NEAR(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 1.0, 1e-5);
      }
    }
}

TEST(SfsRefinement, CoversStartNormalsTurnedAwayFromTheCamera) {
  // The closed-form estimate can pick, on a pixel's cone of equally bright normals, one that
  // faces away from the camera (n_z < 0). Here the true normals of a sphere under a light 45°
  // off the view, with every pixel whose cone reaches behind the view replaced by the cone's
  // normal farthest from it (same brightness, n_z < 0) on every fourth diagonal, as a noisy
  // photo's gradient scatters them. Those pixels are refined like the rest.
  const Rect r = Rect::from_size(96, 96);
  const Vec3 s = Vec3(1, 0, 1).normalized();
  const Image truth = true_normals(sphere(48, -48, 40, 75), r);
  const Image image = render(truth, s);
  Image start = truth, away(r, 1, 0.0f);
  const Vec3 p = (Vec3(0, 0, 1) - s.z() * s).normalized();
  int turned = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      if (truth.at(x, y, 3) < 0.5f || image.at(x, y, 0) <= 0.0f || (x + y) % 4 != 0) continue;
      const double c = Vec3(truth.at(x, y, 0), truth.at(x, y, 1), truth.at(x, y, 2)).dot(s);
      const Vec3 behind = c * s - std::sqrt(1 - c * c) * p;
      if (behind.z() >= 0) continue;
      for (int k = 0; k < 3; ++k) start.at(x, y, k) = float(behind[k]);
      away.at(x, y, 0) = 1.0f;
      ++turned;
    }
  ASSERT_GT(turned, 400);
  SfsRefinementOptions o;
  o.light = s;
  Image out(r, 4);
  refine_shape_from_shading(out, start, image, mask_of(truth), r, o);
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) ASSERT_EQ(out.at(x, y, 3), truth.at(x, y, 3)) << x << "," << y;
  const double before = angular_error(start, truth, r, away).mean_deg;
  const double after = angular_error(out, truth, r, away).mean_deg;
  // Measured: 604 pixels, 115.0° from the truth at the start, 1.16° refined.
  EXPECT_GT(before, 60.0);
  EXPECT_LT(after, 3.0) << "start " << before << "°";
}

TEST(SfsRefinement, RejectsBadLightsAndCalibration) {
  const Rect r = Rect::from_size(8, 8);
  const Image n = true_normals(plane(0, 0), r), image = render(n, kFrontal);
  Image out(r, 4);
  auto kind = [&](const SfsRefinementOptions& o) {
    try {
      refine_shape_from_shading(out, n, image, {}, r, o);
    } catch (const Error& e) {
      return int(e.kind());
    }
    return -1;
  };
  SfsRefinementOptions o;
  o.light = Vec3::Zero();
  EXPECT_EQ(kind(o), int(ErrorKind::BadInput));
  o.light = Vec3(std::nan(""), 0, 1);
  EXPECT_EQ(kind(o), int(ErrorKind::BadInput));
  o.light = Vec3(0, 0, 3);  // not unit: normalised, accepted
  EXPECT_EQ(kind(o), -1);
  o.albedo = 0;
  EXPECT_EQ(kind(o), int(ErrorKind::BadInput));
  o.albedo = 1;
  SfsRefinementOptions bad = o;
  bad.contour = -1;
  EXPECT_EQ(kind(bad), int(ErrorKind::Processing));
  Image small(Rect::from_size(4, 4), 4);
  EXPECT_THROW(refine_shape_from_shading(small, n, image, {}, r, o), Error);
}

}  // namespace
}  // namespace crease
