// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <limits>
#include <span>

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

/// One calibrated light of a photometric-stereo set: a distant light, one per photo.
struct PhotometricLight {
  /// Toward the light, camera space (x right, y up, z toward the camera). Normalised before use,
  /// so any finite non-zero length works; zero (the default, i.e. unset) and NaN are rejected.
  Eigen::Vector3f direction = Eigen::Vector3f::Zero();
  /// The light's RGB brightness (linear, the photos' colour space): each photo is divided by its
  /// light's intensity channel by channel, so lights of different strength and colour agree.
  /// One-channel photos use the mean of the three. Every component must be positive and finite.
  Eigen::Vector3f intensity{1, 1, 1};
};

/// How the per-pixel fit decides which photos to trust.
///
/// The Lambertian model I_k = ρ (N·L_k) e_k holds only where the surface is lit and matte.
/// Each pixel's observations are first screened (not finite, clipped, at or below the shadow
/// level), then trimmed by rank for a first least-squares fit: the darkest are attached or cast
/// shadows and grazing lights whose small values are mostly noise and interreflection; the
/// brightest are specular highlights, which only ever add to the diffuse term. `robust_iterations`
/// passes of iteratively reweighted least squares (Tukey's biweight on the residuals, scale from
/// their median absolute deviation) then refine that fit over every screened observation it
/// predicts to be lit (N·L > 0), so no lit matte observation is lost to the trimming.
/// `least_squares()` turns the trimming and reweighting off.
///
/// Defaults: the first fit uses the middle half of each pixel's values (25% trimmed at each end),
/// wide enough to start inside the reweighting's reach with a highlight on every other light of a
/// shiny sphere (tests: 10% trimmed is not). On DiLiGenT ball (bench/bench_sfs_accuracy) the mean
/// error is 1.95-1.98° for any fractions in 0.1-0.4 after 3 passes, 2.0-2.35° after 1, 1.94°
/// after 10: 3 passes take most of the gain at a third of the cost of 10. With few photos the
/// trims shrink so that `min_inliers` remain.
struct PhotometricStereoOptions {
  /// Light-normalised values (I / e_k, grey) at or below this are shadow. 0: only black (a
  /// clamped or fully shadowed value) is; raise it to the photos' noise floor when known.
  float shadow_level = 0.0f;
  /// Raw image values at or above this, in any channel, are clipped and rejected. Set it to the
  /// white level of integer photos (1.0 as read); floating-point photos have none.
  float saturation_level = std::numeric_limits<float>::infinity();
  /// Fraction of a pixel's screened observations, darkest first, left out of the first fit.
  float dark_fraction = 0.25f;
  /// Fraction of a pixel's screened observations, brightest first, left out of the first fit.
  float bright_fraction = 0.25f;
  /// Reweighting passes after the first fit (0: the trimmed fit is final).
  int robust_iterations = 3;
  /// Tukey biweight cut-off, in robust standard deviations (1.4826 × median absolute residual):
  /// 4.685 gives 95% efficiency on Gaussian noise (Holland & Welsch 1977).
  float tukey_c = 4.685f;
  /// A pixel needs at least this many observations in every fit (3 unknowns: at least 3).
  int min_inliers = 3;
  /// Smallest accepted ratio λ_min/λ_max of the fit's normal matrix Σ w_k L_k L_kᵀ. Noise in the
  /// photos reaches the normal amplified by about sqrt(λ_max/λ_min), so 1e-3 (an amplification up
  /// to ~32) rejects lights that are nearly coplanar, as a few surviving lights at a grazing pixel
  /// often are, rather than returning a normal that is mostly noise.
  double min_conditioning = 1e-3;

  /// Plain least squares over every observation that passes the screening: the textbook method
  /// (Woodham 1980), and the baseline the robust fit is measured against.
  static PhotometricStereoOptions least_squares() {
    PhotometricStereoOptions o;
    o.dark_fraction = 0;
    o.bright_fraction = 0;
    o.robust_iterations = 0;
    return o;
  }
};

/// Photometric stereo (Woodham 1980): a surface's normals and albedo from photos taken from one
/// viewpoint under different distant lights.
///
/// Per pixel of `region`, for the photos k the options accept, minimises
/// Σ_k w_k (I_k / e_k − b·L_k)² over b = ρN (I_k grey: the mean of the channels after dividing by
/// e_k), solving the 3×3 normal equations in double precision; N = b/|b|. The albedo of each
/// channel is then the least-squares ρ_c = Σ w_k (I_kc/e_kc)(N·L_k) / Σ w_k (N·L_k)².
///
/// - `normals` (≥ 4 channels; the first four are written): RGB = unit N in camera space, A = 1;
///   RGBA = 0 where `mask` (optional, channel 0 > 0.5 = inside) excludes the pixel, where fewer
///   than `min_inliers` photos remain, where the fit is ill-conditioned, or where it is not
///   finite.
/// - `albedo` (optional: an empty view is not written; else ≥ 3 channels, the first three
///   written): ρ per channel, linear, the photos' colour space; a one-channel stack gives grey.
/// - `images`: at least three, all with the same bounds and the same channel count (1 = grey or
///   3 = RGB), scene-linear; values that are not finite are treated as missing.
/// - `lights`: one per image, in the same order.
///
/// Inputs a user supplied wrongly (too few photos, mismatched bounds or channels, a light count
/// that differs from the photo count, zero or NaN light directions, bad intensities, lights
/// that do not span three dimensions, bad options) throw BadInput naming the photo or light
/// (counting from 1). Each pixel depends on its own observations only, so the result is
/// identical for any tiling of the region and any thread count.
void photometric_stereo(const ImageView& normals, const ImageView& albedo,
                        std::span<const ConstImageView> images,
                        std::span<const PhotometricLight> lights, const ConstImageView& mask,
                        const Rect& region, const PhotometricStereoOptions& options = {});

}  // namespace crease
