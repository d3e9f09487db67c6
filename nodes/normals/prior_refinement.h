// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

/// One iteration of the refinement against a prior, for progress display and for tests.
struct PriorRefinementProgress {
  int iteration = 0;          ///< 0 is the start, then one per iteration
  double energy = 0;          ///< the objective below with that iteration's albedo and weights
  double brightness_rms = 0;  ///< rms of (model − I) over the lit pixels, image units
};

struct PriorRefinementOptions {
  /// Toward the light, an image vector (x right, y up, z toward the camera); normalised here,
  /// must be finite and non-zero.
  Eigen::Vector3d light{0, 0, 1};
  /// The image model I = ambient + ρ · N·S in the intensity's (linear) units; `albedo` is ρ's
  /// scale (Imax − Imin of a calibration), the unit the weights below are measured in, and ρ
  /// itself where albedo_sigma is 0.
  double ambient = 0.0;
  double albedo = 1.0;
  /// σ (pixels) of the Gaussian window in which ρ is fitted to the photo and the current
  /// shading (a smooth albedo, after Wu et al. 2011), at most 30; 0: ρ = albedo everywhere.
  /// The fit is bilateral: pixels whose ratio (I − ambient)/(N·S) differs from the pixel's by
  /// much more than `albedo_range` (relative) do not count, so albedo steps stay steps
  /// (markers, eyebrows, paint).
  double albedo_sigma = 6.0;
  double albedo_range = 0.1;
  /// σ of the Cauchy loss on brightness residuals, relative to `albedo`: markers, eyebrows and
  /// cast shadows, which no shape explains, stop pulling the surface (0: least squares).
  double robust_scale = 0.1;
  /// λ_d, the weight of the prior term on the detail's height h (pixel units, below): with the
  /// brightness term's ρ² |∇h|² for a detail of spatial frequency ω, h follows the prior at
  /// frequencies below about √λ_d rad/pixel (0.001: wavelengths longer than about 200 pixels)
  /// and the photo above.
  double prior = 0.001;
  /// τ (pixel units) of the Cauchy loss on h in the prior term (0: h², least squares). A single
  /// light fixes only h's slope along the light's tilt: a ridge along the tilt is invisible to
  /// it, and a quadratic prior would pull each line along the tilt to mean zero, taking a
  /// bump's mean off the whole line. The robust prior holds the median instead: the prior is
  /// right on most of a line, and detail is where it is not.
  double prior_scale = 0.1;
  /// λ_s, the weight of the detail's curvature |Δh|². It damps frequencies above about 1/√λ_s
  /// rad/pixel; at 0.001 that is beyond the pixel grid, and what it holds is the checkerboard
  /// that forward-difference normals cannot see (its Laplacian is 8 per unit).
  double smoothness = 0.001;
  /// Gauss–Newton iterations (each re-fitting the albedo and the robust weights first), and
  /// the stopping rule: stop once an iteration lowers the objective by less than `tolerance`
  /// times its value.
  int iterations = 8;
  double tolerance = 1e-4;
  /// Called at the start and after every iteration (optional).
  std::function<void(const PriorRefinementProgress&)> progress;
};

/// Shading-based refinement of a coarse depth: the fitted face rendered into the photo's camera
/// (nodes/mesh/depth_map.h) gets the fine detail the photo's shading shows.
///
/// Unknowns are depths, so the normals are integrable by construction. With Z0 the prior's camera
/// z at a pixel, f = K(0,0) and h the detail's height in pixel units (Z = Z0 + h·Z0/f, the depth
/// change that moves the surface by h pixel widths there), it minimises
///
///   E(h) = Σ_p w_p ((ρ_p N_p(Z)·S + ambient − I_p) / albedo)²       brightness (lit pixels)
///        + λ_s Σ_p (Δh)_p² + λ_d Σ_p h_p²                          smoothness, prior
///
/// where N_p is the unit normal of the perspective surface through the points Z_q K⁻¹(x_q, y_q, 1)
/// of p and its right and lower neighbours (forward differences, as Wu et al.), Δ the 5-point
/// Laplacian where all four neighbours are in the domain, and the data term is the unclamped
/// Lambertian model on pixels brighter than the ambient level (cast and attached shadows say
/// only N·S ≤ 0). The prior term keeps z near the prior at low frequencies only (see `prior`):
/// shading fixes a detail's slopes, not the face's distance. Each iteration fits ρ_p by least
/// squares in a Gaussian window (ρ = G∗(w (I − ambient) s) / G∗(w s²), s = N·S), re-weights
/// the residuals by the Cauchy loss (Geman & Reynolds 1992), then takes one Levenberg–Marquardt
/// step in h solved as a sparse SPD system (nodes/normals/sparse_spd_solve.h), accepted only if
/// it lowers E.
///
/// After Wu, Wilburn, Matsushita & Theobalt, "High-quality shape from multi-view stereo and
/// shading under general illumination" (SIGGRAPH Asia 2011: depth unknowns, forward-difference
/// normals, a smooth albedo, a Laplacian smoothness and a prior on depth) and Or-El et al.,
/// "RGBD-Fusion" (CVPR 2015: refinement of a coarse depth with a fidelity term to it), for one
/// directional light instead of spherical harmonics.
///
/// The domain is the pixels of `region` with a finite positive prior depth (`prior_depth`
/// channel 0, camera z in world units, image rows top down as the camera's pixels), a finite
/// intensity (`intensity` channel 0, linear) and `mask` (optional, channel 0 > 0.5) set. Global
/// (every normal depends on every pixel): not tile-separable, a host passes the whole image.
/// `normals_out` (four channels; must not alias an input) gets unit normals as image vectors,
/// each the mean of the four normals of the pixel's quadrants (so centred on the pixel), A = 1
/// on the domain and 0 elsewhere in `region`; `depth_out` (optional, one channel) the refined
/// camera z (NaN off the domain). Deterministic: the bits do not depend on the thread count.
/// Throws bad input for a light or option that is not finite or out of range, a K that is not a
/// camera's, or an empty domain.
void refine_against_prior(const ImageView& normals_out, const ImageView& depth_out,
                          const ConstImageView& intensity, const ConstImageView& prior_depth,
                          const ConstImageView& mask, const Rect& region, const Eigen::Matrix3d& K,
                          const PriorRefinementOptions& options);

}  // namespace crease
