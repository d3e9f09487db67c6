// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/capture/camera.h"
#include "nodes/capture/markers.h"

namespace crease {

/// Where one camera saw a point: pixels, x right, y down, pixel centres at +0.5
/// (nodes/capture/camera.h).
struct PointView {
  const Camera* camera = nullptr;
  Eigen::Vector2d pixel;
};

/// ∂ project(X) / ∂X: the 2 × 3 Jacobian of a camera's projection at world point X (pixels per
/// world unit). With p = K(RX + t): ∂(p₁/p₃)/∂X = (M₁ − (p₁/p₃) M₃)/p₃, M = KR, and likewise for
/// the second row. X must not be on the camera's principal plane (p₃ ≠ 0).
Eigen::Matrix<double, 2, 3> projection_jacobian(const Camera& camera, const Eigen::Vector3d& world);

/// |project(X) − pixel| in pixels.
double reprojection_error(const PointView& view, const Eigen::Vector3d& world);

/// The linear triangulation of Hartley & Zisserman, "Multiple View Geometry", 2nd ed., §12.2:
/// the point X minimising the algebraic error of x × PX = 0 over the views, by SVD. Each view's
/// pixels are first normalised (H&Z §4.4.4, with the image's frame as the point set: its centre
/// to the origin, its corners at distance √2) and the world is conditioned by the cameras' centres
/// (their mean to the origin, their mean distance from it to 1), so that the result does not
/// depend on the units of either. Returns nothing when the rays meet at infinity (the solution's
/// w is below 1e-9 of the conditioned point's length: more than ~10⁹ baselines away). Needs two
/// or more views with distinct camera centres (else throws Processing).
std::optional<Eigen::Vector3d> triangulate_dlt(std::span<const PointView> views);

struct RefineOptions {
  int max_iterations = 50;
  /// Stop when a step moves the point less than this relative to its distance from the first
  /// view's camera centre.
  double relative_step = 1e-12;
};

/// The point minimising Σ_views |project(X) − pixel|² (the geometric error, H&Z §12.1) from
/// `start`, by Levenberg–Marquardt on X's three coordinates with the analytic Jacobian
/// (projection_jacobian) and Marquardt's diagonal damping. A step is taken only when it lowers
/// the error and keeps the point's side of every camera, so the result's error never exceeds the
/// start's and a point in front of the cameras stays in front.
Eigen::Vector3d refine_point(std::span<const PointView> views, const Eigen::Vector3d& start,
                             const RefineOptions& options = {});

/// One marker seen by both cameras and placed in 3D.
struct TriangulatedMarker {
  std::string name;
  Eigen::Vector3d position;  ///< world units, after refinement
  double error_left = 0;     ///< reprojection error in the left view, pixels
  double error_right = 0;    ///< and in the right view
  double dlt_rms = 0;        ///< RMS over both views of the linear (DLT) point, pixels
  double rms() const;        ///< RMS of error_left and error_right, pixels
};

/// A marker seen by both cameras that has no place in front of both.
struct RejectedMarker {
  std::string name;
  std::string reason;  ///< e.g. "behind the right camera (depth −12.5)"
};

struct StereoTriangulation {
  /// The triangulated markers (3D, world units), in the left set's order.
  Markers points;
  std::vector<TriangulatedMarker> markers;  ///< the same markers, with their errors
  std::vector<std::string> left_only;       ///< seen by the left camera only: left out
  std::vector<std::string> right_only;      ///< seen by the right camera only: left out
  std::vector<RejectedMarker> rejected;     ///< behind a camera or at infinity: left out
};

/// Triangulates the markers both 2D sets name (matched by name): linear DLT, then refine_point.
/// A marker whose point is behind either camera (depth ≤ 0 in its frame) or whose rays meet at
/// infinity is rejected, not placed: such a point comes from a wrong name or calibration, and a
/// face fitted to it would be wrong. Throws BadInput, prefixed by `what` (the cameras' file),
/// when the two cameras share a centre (to 1e-9 relative: no baseline); Processing when a marker
/// set is not 2D (callers check their files, which they can name).
StereoTriangulation triangulate_markers(const Markers& left, const Markers& right,
                                        const Camera& left_camera, const Camera& right_camera,
                                        const std::string& what);

}  // namespace crease
