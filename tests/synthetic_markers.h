// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "nodes/capture/camera.h"
#include "nodes/capture/markers.h"
#include "nodes/image/image.h"

namespace crease::test {

/// A painted dot: a disc, pixels (x right, y down, pixel centres at +0.5).
struct Dot {
  Eigen::Vector2d centre;
  double radius = 4.0;
};

struct DotImageOptions {
  Rect bounds = Rect::from_size(320, 240);
  std::array<float, 3> dot_colour{0.06f, 0.42f, 0.10f};  ///< linear RGB, green paint
  /// Standard deviation of the per-pixel skin texture (relative, multiplies the skin colour) and
  /// of the sensor noise added to every channel afterwards (absolute, linear units).
  double texture = 0.04, noise = 0.005;
  int supersampling = 16;  ///< samples per pixel per axis for the dots' coverage
  std::uint32_t seed = 1;
};

/// A linear-RGB photo of skin (a reddish base colour under smooth shading, with blotches and a
/// per-pixel pore texture) with anti-aliased dots drawn on it: a pixel a dot covers by a fraction
/// a (by supersampling) is a·dot + (1 − a)·skin, both under the same shading.
Image render_dots(const std::vector<Dot>& dots, const DotImageOptions& options = {});

/// `count` named markers ("m00", "m01", ...) on a jittered grid inside `area`, at least
/// `spacing` pixels apart (a face's dots as a side camera sees them).
Markers dot_layout(const Rect& area, int count, double spacing, std::uint32_t seed);

/// Dots at the rows of a 2D marker set, each of radius `radius`.
std::vector<Dot> dots_at(const Eigen::MatrixXd& positions, double radius);

/// Two cameras converging on the world origin like a stereo face rig: 1600 × 1200 pixels,
/// focal length 2000 px, principal point at the image centre, each 600 world units (mm) from the
/// origin and turned ±`half_angle_deg` about the vertical. World: x right, y up, z toward the
/// rig; camera frames as nodes/capture/camera.h (y down, z forward).
struct StereoRig {
  Camera left, right;
};
StereoRig stereo_rig(double half_angle_deg = 15.0);

/// `count` points on a face-sized cap (a sphere of radius 80 about the origin, within 50° of
/// +z, the direction of the rig), uniformly random.
std::vector<Eigen::Vector3d> face_points(int count, std::uint32_t seed);

}  // namespace crease::test
