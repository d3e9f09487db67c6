// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <Eigen/Core>

namespace crease {

/// A calibrated pinhole camera (docs/formats/cameras.md, "Camera JSON"): projection = K·[R|t].
///
/// Frames and units:
/// - World: the mesh's and the 3D markers' units and axes.
/// - Camera frame (the computer-vision one, used by K, R, t): x right, y DOWN, z forward (into the
///   scene); a world point X is at R·X + t. Points in front of the camera have z > 0.
/// - Pixels: continuous image coordinates, x right, y down, origin at the top-left corner of the
///   image, so pixel (i, j) covers [i, i+1) × [j, j+1) and its centre is (i + 0.5, j + 0.5) — the
///   convention of EXR data windows, OpenFX and OIIO. A calibration made with pixel centres at
///   integers (OpenCV's habit) must add 0.5 to K's principal point.
/// - Image vectors (normal and difference maps, light directions: the interface's "camera
///   space"): x right, y UP, z toward the camera. They are the camera frame with y and z negated.
struct Camera {
  int width = 0;   ///< image width in pixels
  int height = 0;  ///< image height in pixels
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< world to camera rotation
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      ///< world to camera translation

  /// The 3×4 matrix K·[R|t].
  Eigen::Matrix<double, 3, 4> projection() const;
  /// The point in the camera frame (z = depth along the optical axis, world units).
  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const { return R * world + t; }
  /// The pixel a world point projects to. Meaningful only for points with to_camera(X).z() > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& world) const;
  /// The camera's centre of projection in world coordinates, −Rᵀt.
  Eigen::Vector3d centre() const { return -R.transpose() * t; }
  /// An image vector (x right, y up, z toward the camera) as a world direction.
  Eigen::Vector3d world_from_image_vector(const Eigen::Vector3d& v) const;
  /// A world direction as an image vector (x right, y up, z toward the camera).
  Eigen::Vector3d image_vector_from_world(const Eigen::Vector3d& d) const;
};

/// A pinhole camera at `eye` looking at `target`, `up` toward the image's top (it need not be
/// perpendicular to the view direction, only not parallel to it), horizontal field of view
/// `fov_degrees`, principal point at the image centre, square pixels: the look-at camera of
/// SCENE.json and of the tests' synthetic views.
Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
               double fov_degrees, int width, int height);

/// Throws BadInput, prefixed by `what` (e.g. "cams.json: left"), when `camera` cannot be used:
/// width or height not positive, a non-finite entry, K singular or not upper triangular with
/// positive focal lengths and K(2,2) = 1 (to 1e-9 relative), or R not a rotation (RᵀR = I within
/// 1e-6 and det R = +1).
void validate_camera(const Camera& camera, const std::string& what);

}  // namespace crease
