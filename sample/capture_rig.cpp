// SPDX-License-Identifier: Apache-2.0
#include "sample/capture_rig.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace crease::sample {

CaptureRig capture_rig(int size) {
  // 600 mm from the head's centre, the face ~550 mm away: a 22° field frames its 210 mm height.
  const Eigen::Vector3d target(0, -4, 20), eye(0, -4, 600), up(0, 1, 0);
  const double fov = 22;
  auto turned = [&](double degrees) {
    const Eigen::AngleAxisd turn(degrees * std::numbers::pi / 180, Eigen::Vector3d::UnitY());
    return look_at(target + turn * (eye - target), target, up, fov, size, size);
  };
  CaptureRig rig;
  rig.front = look_at(eye, target, up, fov, size, size);
  rig.left = turned(-22);
  rig.right = turned(22);
  // The first from above and to the left of the camera: the forehead's horizontal lines and the
  // frown's vertical ones both cross its direction in the image, so both shade. The others are
  // spread around the view axis (~30° off it) so that every normal the camera sees faces two
  // or more of them.
  rig.lights = {Eigen::Vector3d(-0.35, 0.45, 0.82).normalized(),
                Eigen::Vector3d(0.5, 0.15, 0.85).normalized(),
                Eigen::Vector3d(0.05, -0.5, 0.86).normalized()};
  rig.irradiance = 3.0;
  rig.sphere_centre = Eigen::Vector3d(0, -4, 10);
  rig.sphere_radius = 45;
  return rig;
}

}  // namespace crease::sample
