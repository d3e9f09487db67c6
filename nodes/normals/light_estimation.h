// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

struct LightEstimate {
  Eigen::Vector3f light{0, 0, 1};  ///< toward the light, unit, camera space (x right, y up)
  /// The fitted shading model's ends, I = Imin + (Imax − Imin)·max(0, N·S): a by-product, exact
  /// only as far as the assumed normals are.
  float imin = 0.0f, imax = 1.0f;
  std::int64_t contour_pixels = 0;   ///< lit outline pixels of the azimuth fit
  std::int64_t interior_pixels = 0;  ///< pixels of the slant fit
};

struct LightEstimationOptions {
  /// Shadow rejection of the contour fit: it drops the pixels it predicts unlit and fits again,
  /// at most this often.
  int iterations = 6;
  /// Optional one-channel albedo map: the fits see intensity / albedo, a uniform albedo.
  ConstImageView albedo;
};

/// The light of a single-light photo of a roughly convex, matte (Lambertian) object of uniform
/// albedo, from `intensity` (channel 0, scene-linear) and the object's `mask` (channel 0 > 0.5;
/// required), over `region` (the whole silhouette must lie inside it).
///
/// Assumes orthographic view, a directional light on the camera's side, no cast shadows or
/// interreflections, and that the mask's outline is the object's occluding contour (not the
/// image border or an occluder: outline pixels on the region's border are not used).
///
/// 1. Occluding contour (after Nillius & Eklundh, CVPR 2001): at the silhouette the normal is
///    perpendicular to the view, along the outline's outward normal n (from the inflated
///    silhouette below), so there I = Imin + Lx·nx + Ly·ny with (Lx, Ly) the image-plane part of
///    (Imax − Imin)·S. Least squares over the outline pixels, refitted without those it predicts
///    unlit (`iterations`), gives the light's azimuth.
/// 2. Interior: the contour cannot see the slant. The normals of the surface inflated from the
///    silhouette (silhouette_normals: a sphere for a disk) stand in for the unknown ones, and the
///    slant along that azimuth is the one whose model I = Imin + (Imax − Imin)·max(0, N·S) best
///    reproduces both the masked pixels (least squares) and the distribution of their
///    intensities (the same model on matched quantiles): pixels alone dilute the fit where the
///    assumed normals are poor and drift toward grazing lights, the distribution alone is blind
///    to small slants. Exact for a sphere; the error grows as the object departs from its
///    inflated silhouette (concavities, a base cut off by the mask; 0–20° on DiLiGenT's objects).
///
/// Photos over 640 pixels on their longest side are block-averaged to that size first (the
/// light is one vector; this bounds the Poisson solve). Deterministic (sums in row order, one
/// thread). Throws BadInput when the mask has no usable
/// outline or the image shows no shading to fit.
LightEstimate estimate_light(const ConstImageView& intensity, const ConstImageView& mask,
                             const Rect& region, const LightEstimationOptions& options = {});

}  // namespace crease
