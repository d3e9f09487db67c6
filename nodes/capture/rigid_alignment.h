// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/capture/markers.h"

namespace crease {

/// x ↦ scale · rotation · x + translation, on points of 2 or 3 coordinates (the units of the
/// markers it was fitted to). `rotation` is proper (det = +1): a mirror image is never a fit.
struct SimilarityTransform {
  Eigen::MatrixXd rotation;     ///< d × d, orthonormal, det +1
  Eigen::VectorXd translation;  ///< d
  double scale = 1.0;           ///< 1 for a rigid fit

  /// The transform applied to every row of `points` (n × d).
  Eigen::MatrixXd apply(const Eigen::MatrixXd& points) const;
};

/// The least-squares transform taking the rows of `from` onto the matching rows of `to` (same
/// shape, n × d with d = 2 or 3): minimises Σ_k |s R from_k + t − to_k|² over rotations R
/// (det +1), translations t and, when `similarity`, a uniform scale s > 0 (else s = 1).
/// Closed form of Umeyama, "Least-squares estimation of transformation parameters between two
/// point patterns", IEEE PAMI 13(4), 1991: R = U S Vᵀ from the SVD U D Vᵀ of the cross
/// covariance, S = diag(1, ..., 1, det(U)·det(V)), so that the best proper rotation is returned
/// even when the best orthogonal map would be a reflection; s = tr(D S) / σ²_from.
/// Throws BadInput when the points cannot fix a rotation: fewer than 3, or all on one line (in
/// either set), or not finite. `what` names the inputs in messages.
SimilarityTransform fit_similarity(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to,
                                   bool similarity, const std::string& what);

/// A marker set with head motion removed, and how well the rigid markers agreed.
struct Stabilized {
  Markers markers;  ///< the frame's markers (same names, same order), moved onto the neutral
  SimilarityTransform transform;
  /// sqrt(mean over rigid markers of |T(frame_k) − neutral_k|²), in marker units: near zero when
  /// the markers declared rigid really moved rigidly.
  double rms_residual = 0;
};

/// Aligns `frame` to `neutral` by the transform fitted (fit_similarity) on the markers named in
/// `rigid`, matched by name, and applies it to every marker of `frame`, so that head motion does
/// not masquerade as expression. Throws BadInput naming `what` when a rigid marker is missing from
/// either set (listing them), the sets differ in dimension, or the rigid markers are degenerate.
Stabilized stabilize(const Markers& frame, const Markers& neutral,
                     const std::vector<std::string>& rigid, bool similarity,
                     const std::string& what);

}  // namespace crease
