// SPDX-License-Identifier: Apache-2.0
// LDR-ꟻLIP from its published definition: P. Andersson, J. Nilsson, T. Akenine-Möller,
// M. Oskarsson, K. Åström, M. D. Fairchild, "ꟻLIP: A Difference Evaluator for Alternating
// Images", Proc. ACM Comput. Graph. Interact. Tech. 3(2), article 15, 2020 ("the paper" below),
// with the authors' published erratum (the luminance normalisation divides by 116, not 100).
#include "nodes/image/flip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "nodes/image/image.h"
#include "nodes/image/parallel.h"

namespace crease {
namespace {

constexpr double kPi = std::numbers::pi;

// --- Constants -------------------------------------------------------------------------------

// Contrast sensitivity functions, the paper's colour pipeline: each opponent channel's CSF is a
// Gaussian in spatial frequency, a·exp(−b·f²), whose spatial counterpart, sampled in degrees, is
// a·sqrt(π/b)·exp(−π²·x²/b). The achromatic (A) and red–green (RG) channels have one Gaussian,
// the blue–yellow (BY) channel the sum of two. The a, b values are the paper's.
// (A and RG have a1 = 1, which the normalisation to sum 1 cancels.)
constexpr double kA_b1 = 0.0047;
constexpr double kRG_b1 = 0.0053;
constexpr double kBY_a1 = 34.1, kBY_b1 = 0.04;
constexpr double kBY_a2 = 13.5, kBY_b2 = 0.025;
// The filter radius, shared by the three channels: three standard deviations of the widest of the
// Gaussians above (b = 0.04; the spatial Gaussian exp(−π²x²/b) has standard deviation
// sqrt(b / (2π²)) degrees), the rule of the paper's colour pipeline.
constexpr double kWidestB = 0.04;

// The colour difference's compression exponent q_c, and the remapping to [0, 1]: differences
// below p_c · c_max map linearly onto [0, p_t], the rest linearly onto [p_t, 1] (the paper's
// colour pipeline; c_max is the difference between green and blue, computed below).
constexpr double kQc = 0.7;
constexpr double kPc = 0.4;
constexpr double kPt = 0.95;

// The feature pipeline: the edge and point detectors are derivatives of a Gaussian of standard
// deviation σ = 0.5 · w · ppd pixels, w = 0.082 degrees, truncated at 3σ; the feature difference
// is raised to q_f = 0.5 (the paper's feature pipeline).
constexpr double kFeatureWidthDegrees = 0.082;
constexpr double kQf = 0.5;

// Linear sRGB → CIE XYZ (D65), the matrix of IEC 61966-2-1 (sRGB). The reference white
// (Xn, Yn, Zn) is the image of RGB (1, 1, 1), so white maps to L* = 100, a* = b* = 0.
constexpr double kRgbToXyz[3][3] = {
    {0.4124, 0.3576, 0.1805}, {0.2126, 0.7152, 0.0722}, {0.0193, 0.1192, 0.9505}};

struct Colour {
  double xyz_to_rgb[3][3];  // the inverse of kRgbToXyz
  double white[3];          // Xn, Yn, Zn
  double c_max;             // HyAB(Hunt(Lab(green)), Hunt(Lab(blue)))^q_c
};

double srgb_decode(double v) {  // the sRGB transfer function's inverse (IEC 61966-2-1)
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

double lab_f(double t) {  // CIE 1976 L*a*b*: t^(1/3) above (6/29)³, linear below
  constexpr double d = 6.0 / 29.0;
  return t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0;
}

// Linear RGB (already clamped to [0, 1]) → Hunt-adjusted CIELAB.
std::array<double, 3> hunt_lab(const double rgb[3], const double white[3]) {
  double n[3];
  for (int i = 0; i < 3; ++i)
    n[i] =
        (kRgbToXyz[i][0] * rgb[0] + kRgbToXyz[i][1] * rgb[1] + kRgbToXyz[i][2] * rgb[2]) / white[i];
  const double l = 116.0 * lab_f(n[1]) - 16.0;
  const double a = 500.0 * (lab_f(n[0]) - lab_f(n[1]));
  const double b = 200.0 * (lab_f(n[1]) - lab_f(n[2]));
  // The Hunt adjustment: chroma scales with lightness, a*_H = 0.01 L* a*, b*_H = 0.01 L* b*.
  return {l, 0.01 * l * a, 0.01 * l * b};
}

double hyab(const std::array<double, 3>& p, const std::array<double, 3>& q) {
  // HyAB: city-block distance in lightness, Euclidean in the chromatic plane.
  return std::abs(p[0] - q[0]) + std::hypot(p[1] - q[1], p[2] - q[2]);
}

const Colour& colour() {
  static const Colour c = [] {
    Colour k{};
    const auto& m = kRgbToXyz;
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) {
        // The cofactor of m[col][r] over the determinant.
        const int r0 = (col + 1) % 3, r1 = (col + 2) % 3, c0 = (r + 1) % 3, c1 = (r + 2) % 3;
        k.xyz_to_rgb[r][col] = (m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]) / det;
      }
    for (int i = 0; i < 3; ++i) k.white[i] = m[i][0] + m[i][1] + m[i][2];
    const double green[3] = {0, 1, 0}, blue[3] = {0, 0, 1};
    k.c_max = std::pow(hyab(hunt_lab(green, k.white), hunt_lab(blue, k.white)), kQc);
    return k;
  }();
  return c;
}

// --- Kernels ---------------------------------------------------------------------------------

struct Kernels {
  int colour_radius = 0, feature_radius = 0, footprint = 0;
  // Colour: 1D factors of the separable 2D Gaussians, each summing to 1, and the weights of the
  // blue–yellow channel's two Gaussians in its normalised 2D kernel.
  std::vector<float> a, rg, by1, by2;
  float by_w1 = 0, by_w2 = 0;
  // Features: the Gaussian (sums to 1), its first derivative (positive weights sum to 1,
  // negative to −1) and its second derivative (likewise).
  std::vector<float> g, d1, d2;
};

int colour_radius(double ppd) {
  return int(std::ceil(3.0 * std::sqrt(kWidestB / (2.0 * kPi * kPi)) * ppd));
}
double feature_sigma(double ppd) {
  return 0.5 * kFeatureWidthDegrees * ppd;
}
int feature_radius(double ppd) {
  return int(std::ceil(3.0 * feature_sigma(ppd)));
}

void check(const FlipOptions& options) {
  const double ppd = options.pixels_per_degree;
  if (!(ppd > 0.0 && ppd <= 1000.0))
    throw_bad_input("flip: pixels_per_degree must be a number in (0, 1000]");
}

Kernels make_kernels(double ppd) {
  Kernels k;
  k.colour_radius = colour_radius(ppd);
  k.feature_radius = feature_radius(ppd);
  k.footprint = std::max(k.colour_radius, k.feature_radius);

  // The 2D kernel a·sqrt(π/b)·exp(−π²(x² + y²)/b) with x, y in degrees (pixel offset / ppd) is
  // a·sqrt(π/b) · g(x) · g(y). A channel's kernel is the sum of its Gaussians normalised to sum 1:
  // term i sums to c_i = a_i·sqrt(π/b_i)·s_i² (s_i the sum of g_i), so it is the normalised
  // separable filter (g_i / s_i) ⊗ (g_i / s_i) weighted by c_i / Σ c.
  const int rc = k.colour_radius;
  auto gaussian = [&](double b, std::vector<float>& factor) {
    std::vector<double> v(std::size_t(2 * rc + 1));
    double sum = 0;
    for (int i = -rc; i <= rc; ++i) {
      const double x = i / ppd;
      v[std::size_t(i + rc)] = std::exp(-kPi * kPi * x * x / b);
      sum += v[std::size_t(i + rc)];
    }
    factor.resize(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) factor[i] = float(v[i] / sum);
    return sum;
  };
  // A and RG have one Gaussian each: their amplitude cancels in the normalisation.
  gaussian(kA_b1, k.a);
  gaussian(kRG_b1, k.rg);
  const double c1 = kBY_a1 * std::sqrt(kPi / kBY_b1) * std::pow(gaussian(kBY_b1, k.by1), 2);
  const double c2 = kBY_a2 * std::sqrt(kPi / kBY_b2) * std::pow(gaussian(kBY_b2, k.by2), 2);
  k.by_w1 = float(c1 / (c1 + c2));
  k.by_w2 = float(c2 / (c1 + c2));

  // Features. The 2D edge detector ∂/∂x of exp(−(x² + y²)/(2σ²)) is x·g(x) times g(y) (up to
  // sign, which the magnitudes below ignore), the point detector (x²/σ² − 1)·g(x)·g(y) (up to a
  // positive factor, which the normalisation removes). Normalising the 2D kernel's positive
  // weights to sum 1 and its negative weights to −1 normalises the x factor that way and the
  // y factor to sum 1.
  const int rf = k.feature_radius;
  const double sigma = feature_sigma(ppd);
  std::vector<double> g(std::size_t(2 * rf + 1)), d1(g.size()), d2(g.size());
  double sg = 0, d1_pos = 0, d2_pos = 0, d2_neg = 0;
  for (int i = -rf; i <= rf; ++i) {
    const std::size_t j = std::size_t(i + rf);
    g[j] = std::exp(-double(i) * i / (2.0 * sigma * sigma));
    d1[j] = -double(i) * g[j];
    d2[j] = (double(i) * i / (sigma * sigma) - 1.0) * g[j];
    sg += g[j];
    if (d1[j] > 0) d1_pos += d1[j];
    (d2[j] > 0 ? d2_pos : d2_neg) += d2[j];
  }
  k.g.resize(g.size());
  k.d1.resize(g.size());
  k.d2.resize(g.size());
  for (std::size_t j = 0; j < g.size(); ++j) {
    k.g[j] = float(g[j] / sg);
    k.d1[j] = float(d1[j] / d1_pos);  // d1 is odd: its negative weights sum to −d1_pos
    k.d2[j] = float(d2[j] > 0 ? d2[j] / d2_pos : d2[j] / -d2_neg);
  }
  return k;
}

// --- One image through both pipelines ------------------------------------------------------------

// Horizontal-pass channels, per pixel of the band of rows the vertical pass reads.
enum HorizontalChannel { kHA, kHRG, kHBY1, kHBY2, kHEdge, kHPoint, kHSmooth, kHorizontalChannels };
// Opponent-space channels per source pixel: Yy, Cx, Cz, and the luminance Y/Yn the features use.
enum OpponentChannel { kYy, kCx, kCz, kLum, kOpponentChannels };

struct Perceived {
  Image lab;       // over the region: Hunt-adjusted L*, a*, b* of the filtered image
  Image features;  // over the region: ‖edge‖, ‖point‖
};

Perceived perceive(const ConstImageView& src, const Rect& region, const Kernels& k) {
  const Colour& col = colour();
  // Every pixel the filters read, clamped to the image: within this window, clamping an index to
  // the window is clamping it to the image.
  const Rect w = intersect(region.padded(k.footprint), src.bounds());

  // sRGB → linear → XYZ → YyCxCz (the paper's opponent space; Yy = 116 Y/Yn − 16,
  // Cx = 500 (X/Xn − Y/Yn), Cz = 200 (Y/Yn − Z/Zn)), and the luminance Y/Yn = (Yy + 16) / 116.
  Image opp(w, kOpponentChannels);
  parallel_rows(w, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = w.x0; x < w.x1; ++x) {
        const float* p = src.pixel(x, y);
        double lin[3];
        for (int c = 0; c < 3; ++c) lin[c] = srgb_decode(std::clamp(double(p[c]), 0.0, 1.0));
        double n[3];
        for (int i = 0; i < 3; ++i)
          n[i] = (kRgbToXyz[i][0] * lin[0] + kRgbToXyz[i][1] * lin[1] + kRgbToXyz[i][2] * lin[2]) /
                 col.white[i];
        float* o = opp.pixel(x, y);
        o[kYy] = float(116.0 * n[1] - 16.0);
        o[kCx] = float(500.0 * (n[0] - n[1]));
        o[kCz] = float(200.0 * (n[1] - n[2]));
        o[kLum] = float(n[1]);
      }
  });

  // Horizontal pass over the window's rows and the region's columns.
  const Rect hb{region.x0, w.y0, region.x1, w.y1};
  Image h(hb, kHorizontalChannels);
  const int rc = k.colour_radius, rf = k.feature_radius, fp = k.footprint;
  parallel_rows(hb, [&](int y0, int y1) {
    // One row of the window's channels, edge values repeated out to the footprint.
    const int n = region.width() + 2 * fp;
    std::vector<float> row(std::size_t(n) * kOpponentChannels);
    for (int y = y0; y < y1; ++y) {
      for (int i = 0; i < n; ++i) {
        const int x = std::clamp(region.x0 - fp + i, w.x0, w.x1 - 1);
        const float* o = opp.pixel(x, y);
        for (int c = 0; c < kOpponentChannels; ++c)
          row[std::size_t(i) * kOpponentChannels + c] = o[c];
      }
      auto at = [&](int x, int c) {  // x relative to region.x0
        return row[std::size_t(x + fp) * kOpponentChannels + std::size_t(c)];
      };
      for (int x = 0; x < region.width(); ++x) {
        float a = 0, rg = 0, by1 = 0, by2 = 0;
        for (int i = -rc; i <= rc; ++i) {
          const std::size_t j = std::size_t(i + rc);
          a += k.a[j] * at(x + i, kYy);
          rg += k.rg[j] * at(x + i, kCx);
          by1 += k.by1[j] * at(x + i, kCz);
          by2 += k.by2[j] * at(x + i, kCz);
        }
        // The derivative filters sum to zero, so they are applied to differences from the
        // centre: a constant row gives exactly 0, not the rounding of a sum of large terms.
        const float centre = at(x, kLum);
        float edge = 0, point = 0, smooth = 0;
        for (int i = -rf; i <= rf; ++i) {
          const std::size_t j = std::size_t(i + rf);
          const float v = at(x + i, kLum);
          edge += k.d1[j] * (v - centre);
          point += k.d2[j] * (v - centre);
          smooth += k.g[j] * v;
        }
        float* o = h.pixel(region.x0 + x, y);
        o[kHA] = a;
        o[kHRG] = rg;
        o[kHBY1] = by1;
        o[kHBY2] = by2;
        o[kHEdge] = edge;
        o[kHPoint] = point;
        o[kHSmooth] = smooth;
      }
    }
  });

  // Vertical pass over the region, then back to linear RGB, clamp, CIELAB, Hunt.
  Perceived out{Image(region, 3), Image(region, 2)};
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      auto hrow = [&](int dy) { return h.pixel(region.x0, std::clamp(y + dy, w.y0, w.y1 - 1)); };
      const float* centre_row = hrow(0);
      for (int x = 0; x < region.width(); ++x) {
        float a = 0, rg = 0, by1 = 0, by2 = 0;
        for (int j = -rc; j <= rc; ++j) {
          const float* v = hrow(j) + std::size_t(x) * kHorizontalChannels;
          const std::size_t t = std::size_t(j + rc);
          a += k.a[t] * v[kHA];
          rg += k.rg[t] * v[kHRG];
          by1 += k.by1[t] * v[kHBY1];
          by2 += k.by2[t] * v[kHBY2];
        }
        const float by = k.by_w1 * by1 + k.by_w2 * by2;
        const float centre = centre_row[std::size_t(x) * kHorizontalChannels + kHSmooth];
        float ex = 0, px = 0, ey = 0, py = 0;
        for (int j = -rf; j <= rf; ++j) {
          const float* v = hrow(j) + std::size_t(x) * kHorizontalChannels;
          const std::size_t t = std::size_t(j + rf);
          ex += k.g[t] * v[kHEdge];
          px += k.g[t] * v[kHPoint];
          ey += k.d1[t] * (v[kHSmooth] - centre);
          py += k.d2[t] * (v[kHSmooth] - centre);
        }
        float* f = out.features.pixel(region.x0 + x, y);
        f[0] = std::hypot(ex, ey);
        f[1] = std::hypot(px, py);

        // YyCxCz → XYZ (normalised by the white) → linear RGB, clamped to [0, 1].
        const double ny = (double(a) + 16.0) / 116.0;
        const double n[3] = {double(rg) / 500.0 + ny, ny, ny - double(by) / 200.0};
        double xyz[3], rgb[3];
        for (int i = 0; i < 3; ++i) xyz[i] = n[i] * col.white[i];
        for (int i = 0; i < 3; ++i)
          rgb[i] = std::clamp(col.xyz_to_rgb[i][0] * xyz[0] + col.xyz_to_rgb[i][1] * xyz[1] +
                                  col.xyz_to_rgb[i][2] * xyz[2],
                              0.0, 1.0);
        const auto lab = hunt_lab(rgb, col.white);
        float* l = out.lab.pixel(region.x0 + x, y);
        for (int c = 0; c < 3; ++c) l[c] = float(lab[c]);
      }
    }
  });
  return out;
}

}  // namespace

int flip_footprint(const FlipOptions& options) {
  check(options);
  return std::max(colour_radius(options.pixels_per_degree),
                  feature_radius(options.pixels_per_degree));
}

void flip(const ImageView& dst, const ConstImageView& reference, const ConstImageView& test,
          const Rect& region, const FlipOptions& options) {
  require_covers(dst, region, "flip", "destination");
  require_covers(reference, region, "flip", "reference");
  require_covers(test, region, "flip", "test");
  if (reference.channels() < 3 || test.channels() < 3)
    throw_processing("flip: the reference and the test image need three channels (sRGB)");
  check(options);
  if (region.empty()) return;
  const Kernels k = make_kernels(options.pixels_per_degree);
  const Perceived r = perceive(reference, region, k);
  const Perceived t = perceive(test, region, k);
  const double c_max = colour().c_max;
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float* lr = r.lab.pixel(x, y);
        const float* lt = t.lab.pixel(x, y);
        const double distance = std::abs(double(lr[0]) - lt[0]) +
                                std::hypot(double(lr[1]) - lt[1], double(lr[2]) - lt[2]);
        const double e = std::pow(distance, kQc);
        double colour_error = e < kPc * c_max
                                  ? kPt / (kPc * c_max) * e
                                  : kPt + (e - kPc * c_max) / (c_max - kPc * c_max) * (1.0 - kPt);
        // Green–blue is the largest distance in the clamped gamut; the bound only absorbs rounding.
        colour_error = std::min(colour_error, 1.0);
        const float* fr = r.features.pixel(x, y);
        const float* ft = t.features.pixel(x, y);
        const double feature =
            std::max(std::abs(double(fr[0]) - ft[0]), std::abs(double(fr[1]) - ft[1]));
        const double feature_error = std::min(std::pow(feature / std::sqrt(2.0), kQf), 1.0);
        dst.pixel(x, y)[0] =
            colour_error > 0 ? float(std::pow(colour_error, 1.0 - feature_error)) : 0.0f;
      }
  });
}

double flip_mean(const ConstImageView& flip_map, const Rect& region) {
  if (region.empty()) throw_processing("flip_mean: the region is empty");
  require_covers(flip_map, region, "flip_mean", "map");
  std::vector<double> rows(std::size_t(region.height()));
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      double s = 0;
      for (int x = region.x0; x < region.x1; ++x) s += flip_map.pixel(x, y)[0];
      rows[std::size_t(y - region.y0)] = s;
    }
  });
  double sum = 0;
  for (double s : rows) sum += s;
  return sum / double(region.area());
}

}  // namespace crease
