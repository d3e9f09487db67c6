// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/prior_refinement.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/normals/sparse_spd_solve.h"

namespace crease {
namespace {

constexpr double kLitFraction = 0.02;  ///< lit: I > ambient + this × albedo

/// The domain's pixels, their neighbours and their rays.
struct Domain {
  Rect region;
  std::vector<int> index;            ///< per pixel of region, row-major: unknown number, or −1
  std::vector<int> x, y;             ///< per unknown
  std::vector<Eigen::Vector3d> ray;  ///< K⁻¹ (x + ½, y + ½, 1), camera frame (y down, z forward)
  std::vector<double> z0, scale;     ///< prior z; world units per pixel unit of h (Z0 / f)
  int at(int px, int py) const {
    if (!region.contains(px, py)) return -1;
    return index[std::size_t(py - region.y0) * std::size_t(region.width()) +
                 std::size_t(px - region.x0)];
  }
  int size() const { return int(x.size()); }
};

/// A brightness residual's pixel: it and its right and lower neighbours.
struct Facet {
  int p, right, down, diagonal;
};

/// The unnormalised normal of the facet (p, right, down) and its derivatives by the three
/// depths: m = (P_down − P_p) × (P_right − P_p), facing the camera (−z in the camera frame).
struct FacetNormal {
  Eigen::Vector3d m;
  Eigen::Vector3d dm[3];  ///< ∂m/∂Z of p, right, down
};

FacetNormal facet_normal(const Domain& d, const Facet& f, const Eigen::VectorXd& z) {
  assert(f.p >= 0 && f.right >= 0 && f.down >= 0 && f.p < d.size() && f.right < d.size() &&
         f.down < d.size());
  const Eigen::Vector3d &up = d.ray[std::size_t(f.p)], &ur = d.ray[std::size_t(f.right)],
                        &ud = d.ray[std::size_t(f.down)];
  const Eigen::Vector3d ex = z[f.right] * ur - z[f.p] * up;
  const Eigen::Vector3d ey = z[f.down] * ud - z[f.p] * up;
  FacetNormal n;
  n.m = ey.cross(ex);
  n.dm[0] = -up.cross(ex) - ey.cross(up);
  n.dm[1] = ey.cross(ur);
  n.dm[2] = ud.cross(ex);
  return n;
}

/// The albedo fitted at each pixel of the region's rows: ρ_p = Σ_q g w (I_q − a) s_q / Σ_q g w s_q²
/// over pixels q within 3σ, g the Gaussian of σ pixels times a range weight on the ratios
/// (I − a)/s of q and p (σ_r relative to p's): a joint bilateral least-squares fit, so that a
/// step of the albedo (markers, eyebrows, a painted edge) stays a step instead of being read as
/// shading beside it. Separable (a row pass, then a column pass, each weighing by the ratio of
/// the pass's centre pixel: the usual separable approximation of a bilateral filter, Pham & van
/// Vliet 2005), 6σ + 1 taps a pixel and pass rather than (6σ + 1)². `ratio` ≤ 0 marks pixels
/// with no fit (out: 0).
void albedo_fit(const Rect& r, double sigma, double range_sigma, const std::vector<double>& num,
                const std::vector<double>& den, const std::vector<double>& ratio,
                std::vector<double>& out) {
  const int radius = std::max(1, int(std::ceil(3 * sigma)));
  std::vector<double> kernel(std::size_t(radius + 1));
  for (int i = 0; i <= radius; ++i)
    kernel[std::size_t(i)] = std::exp(-0.5 * i * i / (sigma * sigma));
  const int w = r.width(), h = r.height();
  const double inv_range = 1 / (2 * range_sigma * range_sigma);
  // One pass along a line of `count` pixels `stride` apart from `first`: the weighted sums of
  // num and den about each pixel with a ratio.
  std::vector<double> rn(num.size(), 0.0), rd(num.size(), 0.0);
  const auto pass = [&](const std::vector<double>& n_in, const std::vector<double>& d_in,
                        std::vector<double>& n_out, std::vector<double>& d_out, std::size_t first,
                        std::size_t stride, int count) {
    for (int c = 0; c < count; ++c) {
      const std::size_t p = first + std::size_t(c) * stride;
      const double q0 = ratio[p];
      if (!(q0 > 0)) continue;
      double sn = 0, sd = 0;
      for (int i = std::max(-radius, -c); i <= std::min(radius, count - 1 - c); ++i) {
        const std::size_t q =
            std::size_t(std::ptrdiff_t(p) + std::ptrdiff_t(i) * std::ptrdiff_t(stride));
        if (!(ratio[q] > 0)) continue;
        const double dq = (ratio[q] - q0) / q0;
        const double g = kernel[std::size_t(std::abs(i))] * std::exp(-dq * dq * inv_range);
        sn += g * n_in[q];
        sd += g * d_in[q];
      }
      n_out[p] = sn;
      d_out[p] = sd;
    }
  };
  for (int y = 0; y < h; ++y) pass(num, den, rn, rd, std::size_t(y) * std::size_t(w), 1, w);
  std::vector<double> cn(num.size(), 0.0), cd(num.size(), 0.0);
  for (int x = 0; x < w; ++x) pass(rn, rd, cn, cd, std::size_t(x), std::size_t(w), h);
  out.assign(num.size(), 0.0);
  for (std::size_t p = 0; p < num.size(); ++p) out[p] = cd[p] > 1e-12 ? cn[p] / cd[p] : 0.0;
}

class Refinement {
 public:
  Refinement(const Domain& d, const std::vector<Facet>& facets,
             const std::vector<double>& intensity, const std::vector<double>& pixel_intensity,
             const PriorRefinementOptions& o, const Eigen::Vector3d& light)
      : d_(d),
        facets_(facets),
        intensity_(intensity),
        pixel_intensity_(pixel_intensity),
        o_(o),
        s_(light) {
    for (int k = 0; k < d.size(); ++k) {
      const int n[4] = {d.at(d.x[std::size_t(k)] - 1, d.y[std::size_t(k)]),
                        d.at(d.x[std::size_t(k)] + 1, d.y[std::size_t(k)]),
                        d.at(d.x[std::size_t(k)], d.y[std::size_t(k)] - 1),
                        d.at(d.x[std::size_t(k)], d.y[std::size_t(k)] + 1)};
      if (std::min({n[0], n[1], n[2], n[3]}) >= 0)
        laplacians_.push_back({k, n[0], n[1], n[2], n[3]});
    }
    rho_.assign(facets.size(), o.albedo);
    weight_.assign(facets.size(), 1.0);
    prior_weight_.assign(std::size_t(d.size()), 1.0);
  }

  Eigen::VectorXd depth(const Eigen::VectorXd& h) const {
    Eigen::VectorXd z(h.size());
    for (int k = 0; k < h.size(); ++k)
      z[k] = d_.z0[std::size_t(k)] + d_.scale[std::size_t(k)] * h[k];
    return z;
  }

  /// N·S of each facet.
  std::vector<double> shading(const Eigen::VectorXd& z) const {
    std::vector<double> s(facets_.size());
    for (std::size_t i = 0; i < facets_.size(); ++i) {
      const Eigen::Vector3d m = facet_normal(d_, facets_[i], z).m;
      const double len = m.norm();
      s[i] = len > 0 ? m.dot(s_) / len : 0.0;
    }
    return s;
  }

  /// The albedo fitted in its window, and the Cauchy weights of the residuals and of the
  /// prior's, at h.
  void reweight(const Eigen::VectorXd& h) {
    const Eigen::VectorXd z = depth(h);
    const std::vector<double> s = shading(z);
    if (o_.prior_scale > 0)
      for (int k = 0; k < h.size(); ++k) {
        const double t = h[k] / o_.prior_scale;
        prior_weight_[std::size_t(k)] = 1 / (1 + t * t);
      }
    if (o_.albedo_sigma > 0) {
      const Rect& r = d_.region;
      const std::size_t area = std::size_t(r.area());
      // Per pixel (each facet's top-left one, with the facet's N·S): the pixel's own
      // intensity, so that a facet across an albedo step, whose mean intensity lies between
      // the two sides, does not bridge them in the bilateral fit; a facet's albedo is then the
      // mean of its four pixels', as its intensity is the mean of theirs.
      std::vector<double> num(area, 0.0), den(area, 0.0), ratio(area, 0.0), fit;
      const auto pixel = [&](int k) {
        return std::size_t(d_.y[std::size_t(k)] - r.y0) * std::size_t(r.width()) +
               std::size_t(d_.x[std::size_t(k)] - r.x0);
      };
      // A pixel's N·S: the mean of its facets' (each centred on one of its corners), and its
      // weight theirs.
      std::vector<double> s_sum(std::size_t(d_.size()), 0.0), w_sum(s_sum.size(), 0.0);
      std::vector<int> count(s_sum.size(), 0);
      for (std::size_t i = 0; i < facets_.size(); ++i)
        for (int k : {facets_[i].p, facets_[i].right, facets_[i].down, facets_[i].diagonal}) {
          s_sum[std::size_t(k)] += s[i];
          w_sum[std::size_t(k)] += weight_[i];
          ++count[std::size_t(k)];
        }
      for (int k = 0; k < d_.size(); ++k) {
        const int n = count[std::size_t(k)];
        if (n == 0) continue;
        const double si = std::max(s_sum[std::size_t(k)] / n, 0.0), wi = w_sum[std::size_t(k)] / n;
        const double ii = pixel_intensity_[std::size_t(k)] - o_.ambient;
        num[pixel(k)] = wi * ii * si;
        den[pixel(k)] = wi * si * si;
        ratio[pixel(k)] = si > 0.05 && ii > 0 ? ii / si : 0.0;
      }
      albedo_fit(r, o_.albedo_sigma, o_.albedo_range, num, den, ratio, fit);
      for (std::size_t i = 0; i < facets_.size(); ++i) {
        const Facet& f = facets_[i];
        double sum = 0;
        int n = 0;
        for (int k : {f.p, f.right, f.down, f.diagonal})
          if (const double v = fit[pixel(k)]; v > 0) {
            sum += v;
            ++n;
          }
        rho_[i] = n > 0 ? sum / n : o_.albedo;
      }
    }
    if (o_.robust_scale > 0)
      for (std::size_t i = 0; i < facets_.size(); ++i) {
        const double r = (rho_[i] * s[i] + o_.ambient - intensity_[i]) / o_.albedo;
        const double t = r / o_.robust_scale;
        weight_[i] = 1 / (1 + t * t);
      }
  }

  struct Energy {
    double total = 0, brightness_rms = 0;
  };
  Energy energy(const Eigen::VectorXd& h) const {
    const Eigen::VectorXd z = depth(h);
    const std::vector<double> s = shading(z);
    Energy e;
    double sq = 0;
    for (std::size_t i = 0; i < facets_.size(); ++i) {
      const double r = rho_[i] * s[i] + o_.ambient - intensity_[i];
      sq += r * r;
      e.total += weight_[i] * r * r / (o_.albedo * o_.albedo);
    }
    for (const auto& l : laplacians_) {
      const double lap = h[l[1]] + h[l[2]] + h[l[3]] + h[l[4]] - 4 * h[l[0]];
      e.total += o_.smoothness * lap * lap;
    }
    e.total += o_.prior * prior_energy(h);
    e.brightness_rms = facets_.empty() ? 0 : std::sqrt(sq / double(facets_.size()));
    return e;
  }

  /// The Gauss–Newton system at h: A (without damping) and the gradient's negative half.
  void linearise(const Eigen::VectorXd& h, Eigen::SparseMatrix<double>& a,
                 Eigen::VectorXd& b) const {
    const Eigen::VectorXd z = depth(h);
    const int n = int(h.size());
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(facets_.size() * 9 + laplacians_.size() * 25 + std::size_t(n));
    b.resize(n);
    for (int k = 0; k < n; ++k) b[k] = -o_.prior * prior_weight_[std::size_t(k)] * h[k];
    const double inv_albedo2 = 1 / (o_.albedo * o_.albedo);
    for (std::size_t i = 0; i < facets_.size(); ++i) {
      const Facet& f = facets_[i];
      const FacetNormal fn = facet_normal(d_, f, z);
      const double len = fn.m.norm();
      if (!(len > 0)) continue;
      const Eigen::Vector3d nrm = fn.m / len;
      const double s = nrm.dot(s_);
      // ∂(N·S)/∂m = (S − (N·S) N) / |m|.
      const Eigen::Vector3d ds = (s_ - s * nrm) / len;
      const int k[3] = {f.p, f.right, f.down};
      double j[3];
      for (int c = 0; c < 3; ++c) j[c] = rho_[i] * ds.dot(fn.dm[c]) * d_.scale[std::size_t(k[c])];
      const double r = rho_[i] * s + o_.ambient - intensity_[i];
      const double w = weight_[i] * inv_albedo2;
      for (int a0 = 0; a0 < 3; ++a0) {
        b[k[a0]] -= w * j[a0] * r;
        for (int a1 = 0; a1 < 3; ++a1) t.emplace_back(k[a0], k[a1], w * j[a0] * j[a1]);
      }
    }
    for (const auto& l : laplacians_) {
      const double c[5] = {-4, 1, 1, 1, 1};
      double lap = 0;
      for (int a0 = 0; a0 < 5; ++a0) lap += c[a0] * h[l[std::size_t(a0)]];
      for (int a0 = 0; a0 < 5; ++a0) {
        b[l[std::size_t(a0)]] -= o_.smoothness * c[a0] * lap;
        for (int a1 = 0; a1 < 5; ++a1)
          t.emplace_back(l[std::size_t(a0)], l[std::size_t(a1)], o_.smoothness * c[a0] * c[a1]);
      }
    }
    for (int k = 0; k < n; ++k) t.emplace_back(k, k, o_.prior * prior_weight_[std::size_t(k)]);
    a.resize(n, n);
    a.setFromTriplets(t.begin(), t.end());
  }

 private:
  /// Σ φ(h): the Cauchy loss τ² log(1 + (h/τ)²) (h² when τ is 0), whose quadratic majoriser at
  /// the last reweighting is the weighted h² of linearise().
  double prior_energy(const Eigen::VectorXd& h) const {
    if (!(o_.prior_scale > 0)) return h.squaredNorm();
    const double tau2 = o_.prior_scale * o_.prior_scale;
    double sum = 0;
    for (int k = 0; k < h.size(); ++k) sum += tau2 * std::log1p(h[k] * h[k] / tau2);
    return sum;
  }

  const Domain& d_;
  const std::vector<Facet>& facets_;
  const std::vector<double>& intensity_;        ///< per facet: I at its centre (bilinear)
  const std::vector<double>& pixel_intensity_;  ///< per unknown: I at its pixel
  const PriorRefinementOptions& o_;
  Eigen::Vector3d s_;                           ///< toward the light, camera frame
  std::vector<std::array<int, 5>> laplacians_;  ///< centre, left, right, up, down
  std::vector<double> rho_, weight_;            ///< per facet
  std::vector<double> prior_weight_;            ///< per unknown
};

void check_options(const PriorRefinementOptions& o, const Eigen::Matrix3d& K) {
  const auto bad = [](const char* name, double v, const char* want) {
    throw_bad_input(fmt::format("refine against prior: {} {} is not {}", name, v, want));
  };
  if (!o.light.allFinite() || !(o.light.norm() > 0))
    throw_bad_input("refine against prior: the light is not a finite non-zero vector");
  if (!std::isfinite(o.ambient)) bad("ambient", o.ambient, "finite");
  if (!(o.albedo > 0) || !std::isfinite(o.albedo)) bad("albedo", o.albedo, "finite and positive");
  if (!(o.albedo_sigma >= 0) || !(o.albedo_sigma <= 30))
    bad("albedo_sigma", o.albedo_sigma, "in [0, 30] pixels");
  if (!(o.albedo_range > 0) || !std::isfinite(o.albedo_range))
    bad("albedo_range", o.albedo_range, "finite and positive");
  if (!(o.robust_scale >= 0) || !std::isfinite(o.robust_scale))
    bad("robust_scale", o.robust_scale, "finite and ≥ 0");
  if (!(o.prior > 0) || !std::isfinite(o.prior)) bad("prior", o.prior, "finite and positive");
  if (!(o.prior_scale >= 0) || !std::isfinite(o.prior_scale))
    bad("prior_scale", o.prior_scale, "finite and ≥ 0");
  if (!(o.smoothness >= 0) || !std::isfinite(o.smoothness))
    bad("smoothness", o.smoothness, "finite and ≥ 0");
  if (o.iterations < 0 || o.iterations > 1000) bad("iterations", o.iterations, "in [0, 1000]");
  if (!K.allFinite() || !(K(0, 0) > 0) || !(K(1, 1) > 0) || K(2, 2) != 1 || K(1, 0) != 0 ||
      K(2, 0) != 0 || K(2, 1) != 0)
    throw_bad_input("refine against prior: K is not a camera matrix");
}

}  // namespace

void refine_against_prior(const ImageView& normals_out, const ImageView& depth_out,
                          const ConstImageView& intensity, const ConstImageView& prior_depth,
                          const ConstImageView& mask, const Rect& region, const Eigen::Matrix3d& K,
                          const PriorRefinementOptions& o) {
  check_options(o, K);
  require_covers(intensity, region, "refine against prior", "intensity");
  require_covers(prior_depth, region, "refine against prior", "prior depth");
  require_covers(normals_out, region, "refine against prior", "normals output");
  if (!mask.empty()) require_covers(mask, region, "refine against prior", "mask");
  if (!depth_out.empty()) require_covers(depth_out, region, "refine against prior", "depth output");

  Domain d;
  d.region = region;
  d.index.assign(std::size_t(region.area()), -1);
  const Eigen::Matrix3d k_inv = K.inverse();
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) {
      const float z = prior_depth.pixel(x, y)[0];
      if (!(z > 0) || !std::isfinite(z) || !std::isfinite(intensity.pixel(x, y)[0])) continue;
      if (!mask.empty() && !(mask.pixel(x, y)[0] > 0.5f)) continue;
      d.index[std::size_t(y - region.y0) * std::size_t(region.width()) +
              std::size_t(x - region.x0)] = d.size();
      d.x.push_back(x);
      d.y.push_back(y);
      d.ray.push_back(k_inv * Eigen::Vector3d(x + 0.5, y + 0.5, 1));
      d.z0.push_back(z);
      d.scale.push_back(z / K(0, 0));
    }
  if (d.size() == 0)
    throw_bad_input(
        "refine against prior: no pixel has a prior depth, a finite intensity and the mask");

  // Toward the light in the camera frame: the image vector with y and z negated.
  const Eigen::Vector3d n_light = o.light.normalized();
  const Eigen::Vector3d light(n_light.x(), -n_light.y(), -n_light.z());
  std::vector<Facet> facets;
  std::vector<double> lit_intensity, pixel_intensity(std::size_t(d.size()));
  for (int k = 0; k < d.size(); ++k) {
    const int x = d.x[std::size_t(k)], y = d.y[std::size_t(k)];
    pixel_intensity[std::size_t(k)] = intensity.pixel(x, y)[0];
    const Facet f{k, d.at(x + 1, y), d.at(x, y + 1), d.at(x + 1, y + 1)};
    if (f.right < 0 || f.down < 0 || f.diagonal < 0) continue;
    // The facet's normal is the surface's at the corner the four pixels share: the photo is
    // compared there too (bilinearly), not at p's centre half a pixel away.
    const double i = 0.25 * (double(intensity.pixel(x, y)[0]) + intensity.pixel(x + 1, y)[0] +
                             intensity.pixel(x, y + 1)[0] + intensity.pixel(x + 1, y + 1)[0]);
    if (!(i > o.ambient + kLitFraction * o.albedo)) continue;
    facets.push_back(f);
    lit_intensity.push_back(i);
  }

  Refinement refinement(d, facets, lit_intensity, pixel_intensity, o, light);
  Eigen::VectorXd h = Eigen::VectorXd::Zero(d.size());
  // Each step's matrix differs too much from the last for its factor to help (a reused one needed
  // over 60 steps), and the exact factor of these 13-point systems fills in badly.
  SparseSpdSolver solver(0, SpdPreconditioner::kIncompleteFactor);
  double damping = 1e-3;
  for (int it = 0; it < o.iterations; ++it) {
    refinement.reweight(h);
    const auto start = refinement.energy(h);
    if (it == 0 && o.progress) o.progress({0, start.total, start.brightness_rms});
    Eigen::SparseMatrix<double> a;
    Eigen::VectorXd b;
    refinement.linearise(h, a, b);
    // Levenberg–Marquardt: a damped step, accepted when it lowers E; else more damping.
    bool accepted = false;
    double lowered = 0;
    PriorRefinementProgress progress{it + 1, start.total, start.brightness_rms};
    for (int tries = 0; tries < 8 && !accepted; ++tries) {
      Eigen::SparseMatrix<double> damped = a;
      for (int k = 0; k < d.size(); ++k) damped.coeffRef(k, k) += damping * a.coeff(k, k);
      Eigen::VectorXd step = Eigen::VectorXd::Zero(d.size());
      // An inexact step is enough: the energy test below keeps only steps that lower E.
      solver.solve(damped, b, step, 200, 1e-3);
      const Eigen::VectorXd next = h + step;
      const auto e = refinement.energy(next);
      if (e.total < start.total) {
        lowered = start.total - e.total;
        h = next;
        progress.energy = e.total;
        progress.brightness_rms = e.brightness_rms;
        accepted = true;
        damping = std::max(1e-6, damping / 3);
      } else {
        damping *= 4;
      }
    }
    if (o.progress) o.progress(progress);
    if (!accepted || lowered < o.tolerance * start.total) break;
  }

  // The normals, each the mean of its four quadrants' facets, as image vectors.
  const Eigen::VectorXd z = refinement.depth(h);
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) {
      float* out = normals_out.pixel(x, y);
      out[0] = out[1] = out[2] = out[3] = 0;
      if (!depth_out.empty()) depth_out.pixel(x, y)[0] = std::numeric_limits<float>::quiet_NaN();
    }
  for (int k = 0; k < d.size(); ++k) {
    const int x = d.x[std::size_t(k)], y = d.y[std::size_t(k)];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int sx : {-1, 1})
      for (int sy : {-1, 1}) {
        const int qx = d.at(x + sx, y), qy = d.at(x, y + sy);
        if (qx < 0 || qy < 0) continue;
        const Eigen::Vector3d& u = d.ray[std::size_t(k)];
        const Eigen::Vector3d ex = sx * (z[qx] * d.ray[std::size_t(qx)] - z[k] * u);
        const Eigen::Vector3d ey = sy * (z[qy] * d.ray[std::size_t(qy)] - z[k] * u);
        const Eigen::Vector3d m = ey.cross(ex);
        if (m.norm() > 0) sum += m.normalized();
      }
    if (!(sum.norm() > 0)) continue;
    sum.normalize();
    float* out = normals_out.pixel(x, y);
    out[0] = float(sum.x());
    out[1] = float(-sum.y());
    out[2] = float(-sum.z());
    out[3] = 1;
    if (!depth_out.empty()) depth_out.pixel(x, y)[0] = float(z[k]);
  }
}

}  // namespace crease
