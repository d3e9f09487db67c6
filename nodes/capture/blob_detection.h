// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

struct BlobOptions {
  float threshold = 0.5f;  ///< a pixel whose score exceeds this belongs to a blob
  int min_area = 5;        ///< pixels above the threshold; smaller blobs are noise
  int max_area = 5000;     ///< larger blobs are not dots (clothing, background)
  /// Minor over major axis of the blob's second moments (1: a disc, 0: a line); a dot seen
  /// obliquely is an ellipse, so this is a limit on foreshortening as well as on shape.
  double min_roundness = 0.5;
  /// Pixels within this distance (pixels, between centres) of the thresholded blob join its
  /// centroid: the anti-aliased and blurred edge that the threshold cuts off. A lens blur of
  /// standard deviation σ needs about 2σ; each pixel further adds only noise.
  int margin = 2;
  /// Width in pixels of the ring beyond the margin on which the background is fitted.
  int ring = 2;
};

/// One dot found in a score image.
struct Blob {
  /// The background-subtracted score centroid in pixels: x right, y down, pixel (i, j) centred
  /// at (i + 0.5, j + 0.5), in the image's absolute coordinates (those of its bounds).
  Eigen::Vector2d centre;
  int area = 0;            ///< pixels above the threshold
  double roundness = 0.0;  ///< minor over major axis, as BlobOptions::min_roundness
};

/// The blobs kept, and how many were set aside for each reason.
struct BlobDetection {
  std::vector<Blob> blobs;  ///< in raster order of each blob's first pixel
  int too_small = 0, too_large = 0, not_round = 0;
  /// Blobs touching the region's edge (their centroid would be cut off), or with no background
  /// ring left around them, or with no score above that background.
  int unmeasurable = 0;
};

/// Finds the dots of a marker score image (nodes/capture/marker_score.h) inside `region`.
///
/// Pixels above `threshold` are grouped into 8-connected components; each is kept when its area
/// and roundness are within the limits. Its centre is the centroid of w = score − b over the
/// pixels within `margin` of it, where b is a plane a + b·x + c·y fitted by least squares to the
/// score on the `ring` beyond: because the score is linear in a dot's coverage of a pixel, w is
/// proportional to that coverage wherever the background is planar, so the centroid is that of
/// the dot's area (the first moment of an anti-aliased disc) rather than of its thresholded
/// pixels, and a shading or texture gradient across the dot does not pull it. Negative w (noise)
/// is kept, so noise does not bias the centre. Pixels near another blob, and NaN scores, are left
/// out of both sums. Only pixels inside `region` are read. The search is sequential: the result
/// does not depend on threads.
///
/// Throws BadInput for options out of range: a non-finite threshold, min_area < 1,
/// max_area < min_area, min_roundness outside [0, 1], margin < 0 or ring < 1.
BlobDetection detect_blobs(const ConstImageView& score, const Rect& region,
                           const BlobOptions& options);

}  // namespace crease
