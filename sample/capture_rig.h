// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>

#include <Eigen/Core>

#include "nodes/capture/camera.h"

namespace crease::sample {

/// The sample capture's cameras and its calibrated light, in face coordinates (mm; see
/// sample/face_model.h). The front camera looks down −z with +y up, so its image vectors (x
/// right, y up, z toward the camera) are world directions; the left and right cameras are it turned
/// by ∓22° about the vertical through the face, a stereo pair for the markers.
struct CaptureRig {
  Camera front, left, right;
  /// Toward the front photos' directional lights, unit (world, = the front camera's image
  /// space): the first is the single-light shape from shading's, above and left of the camera;
  /// the second from the right, the third from below, for photometric stereo with the first.
  std::array<Eigen::Vector3d, 3> lights;
  /// Each light's irradiance on a surface facing it (linear, equal in R, G and B).
  double irradiance = 0;
  /// The calibration sphere photographed under the same light, where the face will be.
  Eigen::Vector3d sphere_centre;
  double sphere_radius = 0;
};

/// The rig for square photos of `size` × `size` pixels.
CaptureRig capture_rig(int size);

}  // namespace crease::sample
