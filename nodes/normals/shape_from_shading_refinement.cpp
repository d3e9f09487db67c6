// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/shape_from_shading_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/SparseCore>

#include "nodes/image/parallel.h"
#include "nodes/normals/integrability.h"
#include "nodes/normals/pixel_domain.h"
#include "nodes/normals/silhouette_normals.h"
#include "nodes/normals/sparse_spd_solve.h"
#include "nodes/normals/sphere_quadratic.h"

namespace crease {

namespace {

using Vec3 = Eigen::Vector3d;

// The smallest c_pq² (see the header): edges steeper than about 84° (c_pq = cos 84°) count as
// 84° steep, so that those across an occluding contour (m_z → 0) keep some weight.
constexpr double kMinEdgeScale = 0.01;

/// One resolution of the problem: its domain and, per unknown, the observed intensity and the
/// initial normal; with the contour term, also the mean of the inflated silhouette's normals over
/// the pixel and whether the pixel is on the mask's outline (both empty without it).
struct Level {
  PixelDomain domain;
  std::vector<double> intensity;
  std::vector<Vec3> initial;
  std::vector<Vec3> inflated;
  std::vector<char> outline;
};

/// The level at half the resolution. A coarse pixel sees the mean intensity of its fine pixels
/// in the domain (on lit pixels the model is linear in N, so that is the brightness of their
/// mean normal) and their mean initial normal, renormalised; it is on the outline when one of
/// them is, and its inflated normal is their mean (not renormalised, so that it stays the mean
/// over all the image's pixels it covers).
Level coarsen(const Level& fine) {
  PixelDomain domain = fine.domain.coarsened();
  const std::size_t n = std::size_t(domain.size());
  const bool contour = !fine.outline.empty();
  Level coarse{std::move(domain), std::vector<double>(n), std::vector<Vec3>(n),
               std::vector<Vec3>(contour ? n : 0), std::vector<char>(contour ? n : 0)};
  for (int k = 0; k < coarse.domain.size(); ++k) {
    double sum = 0;
    Vec3 normal = Vec3::Zero(), inflated = Vec3::Zero();
    bool outline = false;
    int count = 0;
    for (int i = 0; i < 4; ++i)
      if (int c = coarse.domain.child(fine.domain, k, i); c >= 0) {
        sum += fine.intensity[c];
        normal += fine.initial[c];
        if (contour) {
          inflated += fine.inflated[c];
          outline = outline || fine.outline[c];
        }
        ++count;
      }
    coarse.intensity[k] = sum / count;
    coarse.initial[k] = normal.norm() > 0 ? Vec3(normal.normalized()) : Vec3(0, 0, 1);
    if (contour) {
      coarse.inflated[k] = inflated / count;
      coarse.outline[k] = outline && inflated.norm() > 0;
    }
  }
  return coarse;
}

// The Cauchy loss σ² log(1 + r²/σ²) (r² itself for σ = 0) and the weight 1/(1 + r²/σ²) of its
// quadratic majoriser at r: minimising the majoriser with the weights held lowers the loss
// (half-quadratic minimisation; Geman & Reynolds, PAMI 1992).
double cauchy(double r2, double sigma) {
  return sigma > 0 ? sigma * sigma * std::log1p(r2 / (sigma * sigma)) : r2;
}
double cauchy_weight(double r2, double sigma) {
  return sigma > 0 ? 1.0 / (1.0 + r2 / (sigma * sigma)) : 1.0;
}

/// The unknowns and the objective (see the header) at one level: normals n and heights z on the
/// domain, minimised alternately over z (a weighted Poisson problem) and over n (each pixel's
/// unit normal exactly, in three interleaved colours so that the pixels updated together share
/// no term), with the robust weights refreshed before each. Every step lowers the objective.
class Refinement {
 public:
  /// `smoothness` and `contour` are this level's weights (λ_s, λ_c of the header).
  Refinement(const Level& level, Eigen::VectorXd z_start, std::vector<Vec3> n_start,
             const SfsRefinementOptions& o, double smoothness, double contour)
      : d_(level.domain),
        intensity_(level.intensity),
        n0_(level.initial),
        n_(std::move(n_start)),
        z0_(std::move(z_start)),
        z_(z0_),
        s_(o.light.normalized()),
        o_(o),
        smoothness_(smoothness),
        contour_weight_(contour),
        contour_(contour > 0 ? level.outline.size() : 0, Vec3::Zero()),
        anchor_(Eigen::VectorXd::Constant(d_.size(), o.anchor)),
        edge_weight_(2 * std::size_t(d_.size()), 1.0),
        edge_scale_(2 * std::size_t(d_.size()), 1.0) {
    // h_p on the outline (a unit vector), zero elsewhere.
    for (std::size_t k = 0; k < contour_.size(); ++k)
      if (level.outline[k]) contour_[k] = level.inflated[k].normalized();
    // c_pq² of the header's integrability term. An edge's residual r = m·b, b = e_axis + dz e_z,
    // is |b| times the cosine of the angle between the mean normal m and b, the surface's
    // direction along the edge; on a consistent surface |b| = |(m_axis, m_z)| / |m_z|. Without
    // the scaling steep edges would weigh that angle by |b|² and pass the Cauchy loss's scale
    // sooner. Taken from this level's start normals and held, so that every step stays an
    // exact minimisation of one objective.
    for (int k = 0; k < d_.size(); ++k)
      for (int axis = 0; axis < 2; ++axis)
        if (int q = axis == 0 ? d_.right(k) : d_.up(k); q >= 0) {
          const Vec3 m = 0.5 * (n_[k] + n_[q]);
          const double m2 = m[axis] * m[axis] + m.z() * m.z();
          edge_scale_[2 * std::size_t(k) + axis] =
              std::max(kMinEdgeScale, m2 > 0 ? m.z() * m.z() / m2 : 0.0);
        }
  }

  const std::vector<Vec3>& normals() const { return n_; }
  const Eigen::VectorXd& heights() const { return z_; }

  /// The objective, and the rms of (model − I) over the pixels with a brightness term.
  double energy(double& brightness_rms) const {
    std::vector<double> e(std::size_t(d_.size())), b(std::size_t(d_.size()));
    tbb::parallel_for(tbb::blocked_range<int>(0, d_.size()), [&](const tbb::blocked_range<int>& r) {
      for (int k = r.begin(); k < r.end(); ++k) {
        const Vec3& n = n_[k];
        const double res = lit(k) ? o_.albedo * n.dot(s_) + o_.ambient - intensity_[k] : 0.0;
        double ek = b[k] = res * res;
        for (int axis = 0; axis < 2; ++axis)  // each edge once: rightward and upward
          if (int q = axis == 0 ? d_.right(k) : d_.up(k); q >= 0) {
            const double ri = integrability_residual(n, n_[q], axis, z_[q] - z_[k]);
            ek += o_.integrability *
                  cauchy(edge_scale_[2 * std::size_t(k) + axis] * ri * ri, o_.integrability_scale);
          }
        for (int axis = 0; axis < 2; ++axis)  // second differences centred here
          if (int lo = low(k, axis), hi = high(k, axis); lo >= 0 && hi >= 0)
            ek += smoothness_ * (n_[lo] + n_[hi] - 2 * n).squaredNorm();
        if (on_outline(k)) ek += contour_weight_ * (n - contour_[k]).squaredNorm();
        ek +=
            o_.prior * (n - n0_[k]).squaredNorm() + o_.anchor * (z_[k] - z0_[k]) * (z_[k] - z0_[k]);
        e[k] = ek;
      }
    });
    // Summed in pixel order, so the bits do not depend on how the rows were shared out.
    double sum = 0, bsum = 0;
    long count = 0;
    for (int k = 0; k < d_.size(); ++k) {
      sum += e[k];
      bsum += b[k];
      count += lit(k);
    }
    brightness_rms = count ? std::sqrt(bsum / double(count)) : 0.0;
    return sum;
  }

  /// Lowers the integrability and anchor terms over z for the current normals: a few
  /// conjugate-gradient steps toward their minimum. Each step lowers the objective, and the next
  /// iteration continues from here, so an exact solve would only cost time.
  void solve_heights() {
    update_weights();
    integrability_system(d_, n_, o_.integrability, edge_weight_, anchor_, z0_, a_, b_);
    solver_.solve(a_, b_, z_, 15, 1e-6);
  }

  /// Each pixel's normal, exactly, with its neighbours' held, one colour at a time (see
  /// colour_of). A pixel's terms are all quadratic in its unit normal.
  void solve_normals() {
    for (int colour = 0; colour < 3; ++colour) {
      update_weights();
      tbb::parallel_for(tbb::blocked_range<int>(0, d_.size()),
                        [&](const tbb::blocked_range<int>& r) {
                          for (int k = r.begin(); k < r.end(); ++k) {
                            const auto& p = d_.pixels()[k];
                            if (colour_of(p) == colour) n_[k] = best_normal(k);
                          }
                        });
    }
  }

 private:
  // The neighbours below and above k along an axis (0: left/right, 1: down/up in camera y).
  int low(int k, int axis) const { return axis == 0 ? d_.left(k) : d_.down(k); }
  int high(int k, int axis) const { return axis == 0 ? d_.right(k) : d_.up(k); }

  // Pixels of one colour share no term: (x + 2y) mod 3 differs between any two pixels less
  // than three apart along a row or a column, the reach of the second differences.
  static int colour_of(const PixelDomain::Pixel& p) { return ((p.x + 2 * p.y) % 3 + 3) % 3; }

  // Pixels observed at or below the ambient level say only that N·S ≤ 0: no brightness term
  // there (the clamped model is flat in N on that side).
  bool lit(int k) const { return intensity_[k] > o_.ambient; }

  bool on_outline(int k) const { return !contour_.empty() && contour_[k].squaredNorm() > 0; }

  // Edge e = 2k + axis joins pixel k to its right (axis 0) or upper (axis 1) neighbour. Its
  // weight is that of the quadratic majoriser of its (scaled) Cauchy loss, in r².
  void update_weights() {
    tbb::parallel_for(tbb::blocked_range<int>(0, d_.size()), [&](const tbb::blocked_range<int>& r) {
      for (int k = r.begin(); k < r.end(); ++k)
        for (int axis = 0; axis < 2; ++axis)
          if (int q = axis == 0 ? d_.right(k) : d_.up(k); q >= 0) {
            const double ri = integrability_residual(n_[k], n_[q], axis, z_[q] - z_[k]);
            const std::size_t e = 2 * std::size_t(k) + axis;
            edge_weight_[e] =
                edge_scale_[e] * cauchy_weight(edge_scale_[e] * ri * ri, o_.integrability_scale);
          }
    });
  }

  Vec3 best_normal(int k) const {
    // On the sphere |n|² = 1, so the smoothness and prior terms only contribute linear parts.
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    Vec3 c = o_.prior * n0_[k];
    if (on_outline(k)) c += contour_weight_ * contour_[k];  // |n − h|² = 2 − 2 n·h on the sphere
    if (lit(k)) {
      m += o_.albedo * o_.albedo * s_ * s_.transpose();
      c += o_.albedo * (intensity_[k] - o_.ambient) * s_;
    }
    // An edge's integrability residual is (n + n_q)·b/2 with b = e_axis + dz·e_z, dz the rise
    // from the edge's near end (left or lower pixel) to its far end.
    auto edge = [&](int q, int axis, bool q_is_far) {
      if (q < 0) return;
      const double w = o_.integrability * edge_weight_[2 * std::size_t(q_is_far ? k : q) + axis];
      Vec3 b = Vec3::Zero();
      b[axis] = 1.0;
      b.z() = q_is_far ? z_[q] - z_[k] : z_[k] - z_[q];
      m += 0.25 * w * b * b.transpose();
      c -= 0.25 * w * n_[q].dot(b) * b;
    };
    edge(d_.right(k), 0, true);
    edge(d_.left(k), 0, false);
    edge(d_.up(k), 1, true);
    edge(d_.down(k), 1, false);
    // Second differences: the one centred here, |n_lo + n_hi − 2n|², and those centred on each
    // neighbour q, |n + n_far − 2n_q|² with n_far the pixel beyond q; with |n| = 1 both are
    // linear in n.
    for (int axis = 0; axis < 2; ++axis) {
      const int lo = low(k, axis), hi = high(k, axis);
      if (lo >= 0 && hi >= 0) c += 2 * smoothness_ * (n_[lo] + n_[hi]);
      if (lo >= 0)
        if (int far = low(lo, axis); far >= 0) c += smoothness_ * (2 * n_[lo] - n_[far]);
      if (hi >= 0)
        if (int far = high(hi, axis); far >= 0) c += smoothness_ * (2 * n_[hi] - n_[far]);
    }
    return minimise_quadratic_on_sphere(m, c, &n_[k]);
  }

  const PixelDomain& d_;
  const std::vector<double>& intensity_;
  const std::vector<Vec3>& n0_;
  std::vector<Vec3> n_;
  Eigen::VectorXd z0_, z_;
  Vec3 s_;
  const SfsRefinementOptions& o_;
  double smoothness_;
  double contour_weight_;
  std::vector<Vec3> contour_;  // h_p on the outline, zero elsewhere; empty without the term
  Eigen::VectorXd anchor_;
  std::vector<double> edge_weight_;
  std::vector<double> edge_scale_;  // c_pq² of each edge, see the constructor
  Eigen::SparseMatrix<double> a_;
  Eigen::VectorXd b_;
  SparseSpdSolver solver_{8};  // refactor once the factor needs more than 8 steps
};

struct Solution {
  Eigen::VectorXd z;
  std::vector<Vec3> n;
};

/// The initial normal n0 or its mirror 2(n0·S)S − n0, whichever is closer to `guide` (and faces
/// the camera): the mirror has the same brightness and the opposite tilt about S, the alternative
/// a single image cannot tell apart (concave for convex; see nodes/normals/shape_from_shading.h),
/// which the coarser, integrated solution `guide` settles. The level thus starts from the initial
/// normals' detail rather than from the coarse solution's blur.
Vec3 resolve_ambiguity(const Vec3& n0, const Vec3& guide, const Vec3& s) {
  const Vec3 mirror = 2 * n0.dot(s) * s - n0;
  return mirror.z() > 0 && mirror.dot(guide) > n0.dot(guide) ? mirror : n0;
}

/// Refines `level`, started from the solution at half its resolution (recursively) or, at the
/// coarsest level, from its initial normals and their integral.
Solution solve(const Level& level, int depth, const SfsRefinementOptions& o) {
  const int n = level.domain.size();
  const Vec3 s = o.light.normalized();
  Solution start;
  if (depth + 1 < o.levels && n >= 4 * o.coarsest_pixels) {
    const Level coarse = coarsen(level);
    const Solution c = solve(coarse, depth + 1, o);
    start.z.resize(n);
    start.n.resize(std::size_t(n));
    for (int k = 0; k < n; ++k) {
      const auto& p = level.domain.pixels()[k];
      const Prolongation st = prolongation(coarse.domain, p.x, p.y);
      double z = 0;
      Vec3 normal = Vec3::Zero();
      for (int i = 0; i < st.count; ++i) {
        z += st.weight[i] * c.z[st.index[i]];
        normal += st.weight[i] * c.n[st.index[i]];
      }
      start.z[k] = 2.0 * z;  // heights are in pixels: a coarse pixel is two fine ones
      start.n[k] = resolve_ambiguity(level.initial[k], normal, s);
    }
  } else {
    start.n = level.initial;
    Eigen::SparseMatrix<double> a;
    Eigen::VectorXd b;
    integrability_system(level.domain, start.n, o.integrability, {},
                         Eigen::VectorXd::Constant(n, o.anchor), Eigen::VectorXd::Zero(n), a, b);
    start.z = Eigen::VectorXd::Zero(n);
    SparseSpdSolver().solve(a, b, start.z, 200, 1e-10);
  }

  // The smoothness weight is divided by 4 per level: coarse levels, which settle the shape's low
  // frequencies, are smoothed more than a scale-consistent weight (1/16 per level for second
  // differences) would, which the benchmark found to help where the initial estimate's concave
  // and convex parts are confused (Mozart), at little cost elsewhere. The contour term applies
  // at the coarse levels only (see the header).
  Refinement r(level, std::move(start.z), std::move(start.n), o,
               o.smoothness / double(1 << (2 * depth)), depth > 0 ? o.contour : 0.0);
  double rms = 0, energy = r.energy(rms);
  if (o.progress) o.progress({depth, 0, energy, rms});
  const int iterations = o.iterations << depth;
  for (int it = 1; it <= iterations && n > 0; ++it) {
    r.solve_heights();
    r.solve_normals();
    const double next = r.energy(rms);
    if (o.progress) o.progress({depth, it, next, rms});
    const bool converged = energy - next <= o.tolerance * energy;
    energy = next;
    if (converged) break;
  }
  return {r.heights(), r.normals()};
}

bool masked_in(const ConstImageView& mask, int x, int y) {
  return mask.empty() || mask.pixel(x, y)[0] > 0.5f;
}

bool valid_normal(const float* v) {
  return v[3] > 0.5f && std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) &&
         (v[0] != 0.0f || v[1] != 0.0f || v[2] != 0.0f);
}

/// The initial normal, or for one turned away from the camera (n_z ≤ 0, which the closed-form
/// estimate gives where the cone of normals as bright as the pixel reaches behind the view and the
/// image gradient picks that side) the normal on the same cone nearest the view direction V, as
/// the estimate itself decides a flat pixel (nodes/normals/shape_from_shading.h):
/// C·S + sqrt(1 − C²)·P, C = n·S, with `toward_view` P = (V − (V·S)S)/|V − (V·S)S| (zero for a
/// frontal light, where no cone of a lit pixel reaches behind the view). Its n_z is positive for
/// a lit pixel (C > 0); the view direction stands in otherwise and for a frontal light.
Vec3 facing_camera(const Vec3& n, const Vec3& s, const Vec3& toward_view) {
  if (n.z() > 0) return n;
  const double c = std::clamp(n.dot(s), -1.0, 1.0);
  const Vec3 cone = c * s + std::sqrt(1 - c * c) * toward_view;
  return toward_view.z() > 0 && cone.z() > 0 ? cone : Vec3(0, 0, 1);
}

}  // namespace

void refine_shape_from_shading(const ImageView& normals_out, const ConstImageView& initial_normals,
                               const ConstImageView& intensity, const ConstImageView& mask,
                               const Rect& region, const SfsRefinementOptions& options) {
  const char* op = "refine_shape_from_shading";
  require_covers(normals_out, region, op, "output normals");
  require_covers(initial_normals, region, op, "initial normals");
  require_covers(intensity, region, op, "intensity");
  if (!mask.empty()) require_covers(mask, region, op, "mask");
  if (normals_out.channels() < 4 || initial_normals.channels() < 4)
    throw_processing("refine_shape_from_shading: normal maps need four channels");
  if (!options.light.allFinite() || !(options.light.norm() > 0))
    throw_bad_input("refine_shape_from_shading: the light direction must be finite and non-zero");
  if (!(options.albedo > 0) || !std::isfinite(options.ambient))
    throw_bad_input(
        "refine_shape_from_shading: the albedo must be positive and the ambient finite");
  if (!(options.integrability > 0) || !(options.integrability_scale >= 0) ||
      !(options.smoothness >= 0) || !(options.contour >= 0) || !(options.prior >= 0) ||
      !(options.anchor > 0) || options.levels < 1 || options.iterations < 0)
    throw_processing(
        "refine_shape_from_shading: weights must be non-negative (integrability and anchor "
        "positive), levels at least 1");

  // The unknowns are numbered from the region's corner, so that the pyramid's pixel pairs and
  // the update's colours, hence the bits, do not depend on where the image's origin is (a
  // compositor's rows and a file's data window number the same photo differently).
  const int ox = region.x0, oy = region.y0;
  const PixelDomain domain(Rect::from_size(region.width(), region.height()), [&](int x, int y) {
    return masked_in(mask, ox + x, oy + y) && std::isfinite(intensity.pixel(ox + x, oy + y)[0]) &&
           valid_normal(initial_normals.pixel(ox + x, oy + y));
  });
  const std::size_t n = std::size_t(domain.size());
  const Vec3 light = options.light.normalized();
  const Vec3 off_light = Vec3(0, 0, 1) - light.z() * light;
  const Vec3 toward_view = off_light.norm() > 1e-12 ? Vec3(off_light.normalized()) : Vec3::Zero();
  Level level{domain, std::vector<double>(n), std::vector<Vec3>(n), {}, {}};
  for (int k = 0; k < domain.size(); ++k) {
    const auto& p = domain.pixels()[k];
    level.intensity[k] = intensity.pixel(ox + p.x, oy + p.y)[0];
    const float* v = initial_normals.pixel(ox + p.x, oy + p.y);
    level.initial[k] = facing_camera(Vec3(v[0], v[1], v[2]).normalized(), light, toward_view);
  }
  if (options.contour > 0 && !mask.empty() && n > 0) {
    const Image inflated = silhouette_normals(mask, region);
    // A neighbour outside the region is the image's edge, not the subject's outline.
    const auto outside = [&](int x, int y) {
      return region.contains(x, y) && !masked_in(mask, x, y);
    };
    level.inflated.resize(n);
    level.outline.resize(n);
    for (int k = 0; k < domain.size(); ++k) {
      const auto& p = domain.pixels()[k];
      const int x = ox + p.x, y = oy + p.y;
      const float* v = inflated.pixel(x, y);
      level.inflated[k] = Vec3(v[0], v[1], v[2]);
      level.outline[k] =
          outside(x - 1, y) || outside(x + 1, y) || outside(x, y - 1) || outside(x, y + 1);
    }
  }
  const Solution result = solve(level, 0, options);

  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const int k = level.domain.index(x - ox, y - oy);
        float* out = normals_out.pixel(x, y);
        for (int c = 0; c < 3; ++c) out[c] = k < 0 ? 0.0f : float(result.n[k][c]);
        out[3] = k < 0 ? 0.0f : 1.0f;
      }
  });
}

}  // namespace crease
