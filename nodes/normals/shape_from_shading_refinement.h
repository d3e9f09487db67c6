// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

/// One iteration of the refinement, for progress display and for tests.
struct SfsRefinementProgress {
  int level = 0;              ///< resolution: 0 is the image's, each level above halves it
  int iteration = 0;          ///< 0 is the level's start, then one per iteration
  double energy = 0;          ///< the objective below at that level (never rises within a level)
  double brightness_rms = 0;  ///< rms of (model − I) over the lit pixels, image units
};

/// SfsRefinementOptions::contour for a mask that is the subject's silhouette: the weight
/// bench/bench_sfs_accuracy measured (its masks all are).
constexpr double kSilhouetteContourWeight = 1.0;

struct SfsRefinementOptions {
  /// Toward the light, camera space (x right, y up, z to camera); normalised here, must be
  /// finite and non-zero.
  Eigen::Vector3d light{0, 0, 1};
  /// The image model I = ambient + albedo · max(0, N·S), in the intensity's (linear) units. In
  /// the closed-form estimate's terms, Imin = ambient and Imax = ambient + albedo.
  double albedo = 1.0;
  double ambient = 0.0;
  /// Weights of the objective's terms, relative to the brightness term (see below). The
  /// integrability weight was tuned on bench/bench_sfs_refinement (Lambertian renders of Mozart
  /// and DiLiGenT). Scale and smoothness were swept together on bench/bench_sfs_accuracy's 44
  /// rows (mean refined error; 0.2 and 0.2 before: 15.55°): scale 0.05/0.07/0.1/0.15/0.2/0.3
  /// with smoothness 0.2 gave 16.64/15.63/15.17/15.48/15.55/15.58°; with smoothness 0.1, scale
  /// 0.08/0.1/0.12 gave 15.31/15.06/15.12° (smoothness 0.05 at scale 0.1: 15.57°). The lower
  /// pair helps the frontal rows, where integrability alone fixes the azimuth (their mean
  /// 15.0° → 13.7°), and costs the oblique ones a little (16.1° → 16.4°). Neighbouring settings
  /// move single rows by several degrees between local minima: differences under ~0.15° in the
  /// mean are noise.
  double integrability = 0.3;
  /// σ of the Cauchy loss on integrability residuals (0: plain least squares). Residuals are
  /// cosines of the angle between an edge's mean normal and the surface along the edge (see
  /// below), so σ is about a sine of an angle (0.1: about 6°), steep or not; edges much beyond σ
  /// (depth discontinuities, occlusions inside the mask) stop pulling the normals toward a
  /// continuous surface.
  double integrability_scale = 0.1;
  double smoothness = 0.1;
  /// Weight of the occluding-contour term at the coarse levels (0: none). Only for a `mask`
  /// whose outline is the subject's silhouette against a background (the whole object in view):
  /// there the surface turns away from the camera, which settles the convex/concave choice that
  /// one light leaves open along the whole outline. bench/bench_sfs_accuracy (its masks are
  /// silhouettes) measured weight 1 against none: its 44 rows' mean refined error 13.69° →
  /// 13.47° (worst row over its formula 0.91 → 0.81), and under the held-out lights over the ten
  /// DiLiGenT objects 13.20° → 12.89° (80 rows; over 0.6 of the formula 19 → 12 rows). At the
  /// image's level too it moved the edge pixels' normals off the truth (ball: 0.03° → 0.14°).
  double contour = 0.0;
  double prior = 0.0;
  /// Weight of Σ (z − z_start)², which only fixes each component's height.
  double anchor = 1e-6;
  /// Iterations at the image's level, doubled per coarser level (where they are cheap, and the
  /// low frequencies that local updates move slowly need them), and the stopping rule: a level
  /// stops early when an iteration lowers its objective by less than `tolerance` times its value
  /// (rarely, on bench/bench_sfs_accuracy's renders: at 60 iterations, 1e-5 instead of 1e-4
  /// moved four of its 44 rows by at most 0.05° and left the mean at 15.06°).
  /// bench_sfs_accuracy's mean refined error at 60/90/120 iterations: 15.07/14.76/14.55°, most
  /// rows a little better with each step (convergence, not a lucky basin), in about 205/222/262 s
  /// for its 44 rows on two cores.
  int iterations = 120;
  double tolerance = 1e-4;
  /// Coarse to fine: up to `levels` resolutions, halving while the domain keeps at least
  /// `coarsest_pixels` pixels; each level starts from the one below it. 1000 rather than 2000
  /// gives bench/bench_sfs_accuracy's smaller objects (reading, cow, goblet) one more level; on
  /// reading, whose frontal rows it otherwise left near the formula, that mattered most.
  int levels = 4;
  int coarsest_pixels = 1000;
  /// Called at each level's start and after every iteration (optional).
  std::function<void(const SfsRefinementProgress&)> progress;
};

/// Shape from shading by optimisation, started from any normal map (e.g. the closed-form
/// estimate of nodes/normals/shape_from_shading): it enforces what a per-pixel formula ignores.
/// Over unit normals n and heights z (pixel units) on the domain it minimises
///
///   E(n, z) = Σ_p (albedo·n_p·S + ambient − I_p)²                           brightness
///           + λ_i Σ_pq ρ_σ(c_pq (m_axis + m_z (z_q − z_p))),  m = (n_p + n_q)/2  integrability
///           + λ_s Σ_p Σ_axis |n_p−e − 2 n_p + n_p+e|²                        smoothness
///           + λ_c Σ_p∈outline |n_p − h_p|²                                    contour
///           + λ_p Σ_p |n_p − n0_p|² + λ_a Σ_p (z_p − z_start,p)²               prior, anchor
///
/// over 4-neighbour pairs pq (q right of or above p), with ρ_σ the Cauchy loss of scale σ
/// (integrability_scale), c_pq = |m°_z| / |(m°_axis, m°_z)| (at least 0.1) from the normals m°
/// the level starts from: the residual m·(e_axis + Δz e_z) is the cosine of the angle between m
/// and the surface's direction along the edge times that direction's length, about 1/c_pq, so
/// c_pq measures every edge in angle rather than weighting steep ones by their steepness squared
/// (and sending them past σ sooner); held over the level so that each step stays an exact
/// minimisation of one objective. The second differences run along x and y (e: one pixel) where
/// both neighbours are in the domain: they penalise changes of curvature, not curvature, so a
/// sphere or a cylinder costs nothing and is not flattened. The contour term (Ikeuchi & Horn,
/// "Numerical shape from shading and occluding boundaries", Artificial Intelligence 1981: at an
/// occluding contour the normal is known) holds the pixels on the mask's outline (those with a
/// 4-neighbour in the region but outside the mask, at a coarse level those with such a fine pixel)
/// near h_p, the mean over the pixel of the normals of the surface inflated from the silhouette
/// (nodes/normals/silhouette_normals.h), which turn perpendicular to the view along the outline's
/// outward normal; it applies at the coarse levels only, where it settles the shape, and leaves
/// the image's level to the photo, where a pixel's centre lies inside the outline and its normal
/// is not perpendicular. The integrability term ties the normals
/// to a height field in the n_z-weighted form of nodes/normals/integrability.h, so that the normals
/// become (nearly) the gradient field of a surface; that, not the brightness alone, is what fixes
/// the normal's azimuth about S that a single image leaves open. The brightness term uses the
/// unclamped model on lit pixels (I > ambient), so a normal turned away from the light is pulled
/// back; pixels at or below the ambient level get no brightness term (the clamped model says only
/// N·S ≤ 0).
///
/// Formulation: Horn & Brooks, "The variational approach to shape from shading" (CVGIP 1986)
/// and Horn, "Height and gradient from shading" (IJCV 1990), which couple normals and heights by
/// an integrability penalty (here in unit normals rather than gradients, bounded at occluding
/// contours), surveyed in Zhang, Tsai, Cryer & Shah, "Shape from shading: a survey" (PAMI 1999);
/// the height step is Poisson integration (Frankot & Chellappa 1988; Quéau, Durou & Aujol,
/// "Normal integration: a survey", JMIV 2018). Solver: alternating exact minimisation, z by a
/// weighted Poisson solve, each unit normal by a 3×3 quadratic on the sphere (three colours),
/// the Cauchy loss by iterative reweighting (Geman & Reynolds 1992), so that each iteration lowers
/// E; coarse to fine over a pyramid of the domain (the smoothness weight divided by 4 per level),
/// which lets the low frequencies that a local method moves slowly settle at the coarse levels.
/// Starts, at the coarsest level, from the (averaged) initial normals and their integral; each
/// finer level from the coarser heights and, per pixel, the initial normal or its mirror about S
/// (same brightness, opposite tilt: the concave/convex ambiguity of the closed-form estimate),
/// whichever is closer to the coarser solution, so that the initial normals' fine detail is kept
/// where their sign was wrong.
/// Deterministic: the bits do not depend on the thread count, nor on where the region lies (the
/// same pixels moved by any offset give the same normals).
///
/// The domain is the pixels of `region` where the initial normals are valid (A > 0.5, finite,
/// non-zero), the intensity is finite and `mask` (optional, channel 0 > 0.5) is set; `intensity`
/// channel 0 is linear. An initial normal turned away from the camera (n_z ≤ 0: the closed-form
/// estimate gives some where the brightness allows normals behind the view) starts as the normal
/// of the same brightness nearest the view direction, so that the refined map covers every pixel
/// the estimate does. Refinement is a global operation over that whole domain (every normal
/// depends on every pixel): it is not tile-separable, and a host must pass the whole image as
/// the region. `normals_out` (four channels; must not alias an input) gets the refined unit
/// normals with A = 1 on the domain, and 0 elsewhere in `region`.
void refine_shape_from_shading(const ImageView& normals_out, const ConstImageView& initial_normals,
                               const ConstImageView& intensity, const ConstImageView& mask,
                               const Rect& region, const SfsRefinementOptions& options);

}  // namespace crease
