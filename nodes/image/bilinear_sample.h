// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

/// A vector map (RGB = a vector, A = validity) read between pixel centres.
struct BilinearSample {
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();  ///< validity-weighted mean, not premultiplied
  double weight = 0;                              ///< Σ w_k a_k, in [0, 1]
};

/// The validity-weighted bilinear sample of the RGBA view `map` at continuous pixel position
/// `position` (x right, y down; pixel (i, j)'s centre at (i + 0.5, j + 0.5), see
/// nodes/image/rect.h).
///
/// With w_k the bilinear weights of the four pixels whose centres surround the position and a_k
/// their validity A clamped to [0, 1] (0 for pixels outside the view's bounds or with non-finite
/// RGB): rgb = Σ w_k a_k RGB_k / Σ w_k a_k, weight = Σ w_k a_k. Where the sample straddles
/// invalid pixels the vector comes from the valid ones alone (no invalid RGB leaks in) and the
/// weight falls softly from 1 to 0; rgb = 0 where the weight is 0.
BilinearSample sample_bilinear(const ConstImageView& map, const Eigen::Vector2d& position);

}  // namespace crease
