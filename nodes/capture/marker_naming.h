// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/capture/markers.h"
#include "nodes/capture/rigid_alignment.h"

namespace crease {

struct MarkerNamingOptions {
  /// A detection names a layout marker when it is the nearest to the marker's place (the layout
  /// moved by the fitted transform) and closer than `gate` times that marker's distance to its
  /// nearest layout neighbour. At 0.5 or less no detection can be within the gate of two markers
  /// (triangle inequality), so the assignment is unambiguous without a global matching; larger
  /// values are refused.
  double gate = 0.4;
  /// Naming searches initial rotations in [−max, +max] degrees (image plane) in `rotation_step`
  /// steps; each start is refined by iterative closest points.
  double max_rotation_deg = 45.0;
  double rotation_step_deg = 5.0;
  int iterations = 30;  ///< iterative-closest-point rounds per start, at most
  /// Tracking: the layout is the previous frame's positions in the same camera, so the search
  /// starts from the identity alone (no centring, scaling or rotation search).
  bool track = false;
};

/// Detections named after a layout.
struct NamedMarkers {
  Markers named;  ///< the layout markers that were found, in layout order, at their detections
  std::vector<std::string> unmatched;  ///< layout markers with no detection in their gate
  int extra = 0;                       ///< detections that name no layout marker (ignored)
  SimilarityTransform transform;       ///< layout → image, fitted to the named markers
  double rms_residual = 0;  ///< pixels: RMS of |transform(layout) − detection| over the named
  /// Every layout marker, in layout order: at its detection when found, else where the transform
  /// puts it. The layout for the next frame when tracking, so a marker hidden for a frame is
  /// found again when it reappears.
  Markers tracked;
};

/// Names 2D detections (pixels) after `layout` (2D markers, pixels of a reference image of the
/// same kind of view).
///
/// The method (no random sampling, so the same inputs always give the same names):
/// 1. Start: the layout's coordinate-wise median moved onto the detections', scaled by the ratio
///    of their median distances from those medians (medians, so a few missing markers or extra
///    blobs do not pull the start), and rotated by each angle of the rotation search.
///    When tracking, the identity alone.
/// 2. Iterative closest points (Besl & McKay, IEEE PAMI 14(2), 1992) with a similarity
///    transform: match each layout marker to its nearest detection within the gate, refit the
///    transform to the matches by least squares (Umeyama, see fit_similarity), until the matches
///    stop changing.
/// 3. The start with the most matches wins (ties: the lower RMS residual, then the smaller
///    rotation); its matches are the names.
///
/// Throws BadInput, prefixed by `what` (the layout's file), when the layout is not 2D, has fewer
/// than 3 markers, has two markers at the same place, or the options are out of range
/// (0 < gate ≤ 0.5, max_rotation_deg ≥ 0, rotation_step_deg > 0, iterations ≥ 1).
NamedMarkers name_markers(const Markers& layout, const std::vector<Eigen::Vector2d>& detections,
                          const MarkerNamingOptions& options, const std::string& what);

}  // namespace crease
