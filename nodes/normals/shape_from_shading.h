// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <limits>

#include <Eigen/Core>

#include "nodes/image/gradient.h"
#include "nodes/image/image_view.h"

namespace crease {

struct ShapeFromShadingOptions {
  /// Toward the light, camera space (x right, y up, z toward the camera); normalised first. It
  /// must be on the camera's side (z > 0): the tilt's sign below depends on it.
  Eigen::Vector3f light{0, 0, 1};
  /// The intensity of shadow (ambient, black level) and of a surface facing the light, in the
  /// units of intensity / albedo. Imax must exceed Imin.
  float imin = 0.0f, imax = 1.0f;
  /// Intensity (before the albedo division) at or above which a pixel is clipped, so unusable.
  float saturation = std::numeric_limits<float>::infinity();
  ImageGradientOptions gradient;
  /// Optional one-channel albedo map (relative: 1 is the albedo Imax was measured with). The
  /// intensity is divided by it before C and the gradient, so albedo edges cast no tilt.
  ConstImageView albedo;
  /// |G| (in units of C per pixel) at or below which the image is flat: the tilt is then
  /// undetermined and taken from the view direction (see shape_from_shading).
  float flat_gradient = 1e-6f;
};

/// Pixels beyond a region's edge that shape_from_shading reads (the gradient's footprint).
int shape_from_shading_footprint(const ShapeFromShadingOptions& options);

/// Normals from one photo under a calibrated directional light S (Lambertian surface, uniform or
/// given albedo), the method's equations 1–2:
///
///   C = (I − Imin) / (Imax − Imin)                       cos(N, S), clamped to ≤ 1
///   G = ∇I − (∇I·S) S                                    ∇I = (Ix, Iy, 0), camera frame (y up)
///   N = C·S − sqrt(1 − C²) · G / |G|
///
/// The sign is minus, not the printed plus. Derivation, on a sphere N(x, y) = (x, y, √(1−x²−y²))
/// (unit radius, orthographic): I = N·S, so ∇I = (Sx − Sz·x/Nz, Sy − Sz·y/Nz); as a 3D vector that
/// is S − (Sz/Nz)·N. Taking off its component along S gives G = −(Sz/Nz)·(N − C·S): for a light on
/// the camera's side (Sz > 0) the gradient points *against* the tilt N − C·S (brightness rises
/// toward the point facing the light), and N = C·S − sqrt(1 − C²)·G/|G| holds exactly, for any
/// such S. With the plus sign the tilt is mirrored through S (90° mean error on a frontally lit
/// sphere). On other surfaces the formula is exact where the surface is locally spherical
/// (umbilic, convex); where it curves the other way (concave, e.g. the troughs of wrinkles) the
/// tilt comes out mirrored: the refinement's job.
///
/// Flat image (|G| ≤ flat_gradient, e.g. a plane): shading says only how far N is from S, not in
/// which direction. Where C = 1 that does not matter (N = S). Otherwise N is the candidate on that
/// cone closest to the view direction V = (0, 0, 1) (a frontal photo's surfaces face the camera;
/// exact for a plane facing it): N = C·S + sqrt(1 − C²)·P/|P|, P = V − (V·S)S. With a frontal
/// light every candidate is equally close, and the pixel is marked invalid.
///
/// Writes `normals` (4 channels: unit xyz camera space, A = 1 valid, 0 invalid with xyz = 0) over
/// `region`. `intensity` (channel 0, scene-linear, e.g. the working space's luminance) and the
/// optional `mask` (channel 0 > 0.5 is the subject) and albedo are read up to
/// shape_from_shading_footprint() beyond the region, within the intensity's bounds: they must
/// cover that, and a tile matches the whole image when the host supplies it. A pixel is invalid
/// where masked out, in shadow (I/albedo ≤ Imin), clipped (I ≥ saturation), not finite, or with an
/// albedo that is not positive. In the gradient, masked-out and unusable pixels read as Imin:
/// the dark backdrop against which a convex subject's gradient points inward at its silhouette,
/// as it does on the surface, whatever the photo's real background.
///
/// Throws BadInput for a zero, NaN or rear light and for Imax ≤ Imin.
void shape_from_shading(const ImageView& normals, const ConstImageView& intensity,
                        const ConstImageView& mask, const Rect& region,
                        const ShapeFromShadingOptions& options);

}  // namespace crease
