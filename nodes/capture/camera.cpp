// SPDX-License-Identifier: Apache-2.0
#include "nodes/capture/camera.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {
namespace {

// Camera frame (y down, z forward) <-> image vectors (y up, z toward the camera).
const Eigen::Vector3d kFlipYZ(1.0, -1.0, -1.0);

}  // namespace

Eigen::Matrix<double, 3, 4> Camera::projection() const {
  Eigen::Matrix<double, 3, 4> Rt;
  Rt << R, t;
  return K * Rt;
}

Eigen::Vector2d Camera::project(const Eigen::Vector3d& world) const {
  Eigen::Vector3d p = K * to_camera(world);
  return p.head<2>() / p.z();
}

Eigen::Vector3d Camera::world_from_image_vector(const Eigen::Vector3d& v) const {
  return R.transpose() * v.cwiseProduct(kFlipYZ);
}

Eigen::Vector3d Camera::image_vector_from_world(const Eigen::Vector3d& d) const {
  return (R * d).cwiseProduct(kFlipYZ);
}

Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
               double fov_degrees, int width, int height) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(up).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.R.row(0) = right.transpose();
  camera.R.row(1) = down.transpose();
  camera.R.row(2) = forward.transpose();
  camera.t = -camera.R * eye;
  const double focal = 0.5 * width / std::tan(0.5 * fov_degrees * std::numbers::pi / 180);
  camera.K << focal, 0, 0.5 * width, 0, focal, 0.5 * height, 0, 0, 1;
  return camera;
}

void validate_camera(const Camera& camera, const std::string& what) {
  auto fail = [&](const std::string& problem) {
    throw_bad_input(fmt::format("{}: {}", what, problem));
  };
  if (camera.width <= 0 || camera.height <= 0)
    fail(fmt::format("width and height must be positive, got {}x{}", camera.width, camera.height));
  if (!camera.K.allFinite() || !camera.R.allFinite() || !camera.t.allFinite())
    fail("K, R and t must hold finite numbers");
  const Eigen::Matrix3d& K = camera.K;
  double scale = K.cwiseAbs().maxCoeff();
  double tolerance = 1e-9 * scale;
  if (std::abs(K(1, 0)) > tolerance || std::abs(K(2, 0)) > tolerance ||
      std::abs(K(2, 1)) > tolerance)
    fail("K must be upper triangular ([[fx, s, cx], [0, fy, cy], [0, 0, 1]])");
  if (std::abs(K(2, 2) - 1.0) > 1e-9) fail(fmt::format("K[2][2] must be 1, got {}", K(2, 2)));
  if (!(K(0, 0) > 0) || !(K(1, 1) > 0))
    fail(fmt::format("K is singular or flipped: focal lengths fx = {}, fy = {} must be positive",
                     K(0, 0), K(1, 1)));
  double orthogonality =
      (camera.R.transpose() * camera.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality > 1e-6)
    fail(fmt::format("R is not orthonormal (|RᵀR − I| = {:.3g}, tolerance 1e-6)", orthogonality));
  if (camera.R.determinant() < 0) fail("R is a reflection (det R = −1), not a rotation");
}

}  // namespace crease
