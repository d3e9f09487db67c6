// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "nodes/expression/expression_weights.h"
#include "nodes/image/image_view.h"

namespace crease {

/// How well example i's detail is predicted when it is left out. Errors are the mean, over the
/// compared pixels, of the Euclidean length of the RGB difference D_predicted − D_i (units of a
/// normal-vector difference; 0 is perfect).
struct LeaveOneOutRow {
  double expression_space = 0;  ///< D = Σ_{j≠i} c_j D_j, c from the other examples' markers
  double nearest_example = 0;   ///< D = D_j of the example whose markers are nearest to i's
  double zero_detail = 0;       ///< D = 0 (the neutral's detail): mean |D_i|
  int nearest = -1;             ///< that nearest example's index
  Eigen::VectorXd weights;      ///< c over all examples (c_i = 0)
  double marker_residual = 0;   ///< |G_i − Σ c_j G_j|, marker units: 0 when i is inside the hull
};

struct LeaveOneOutReport {
  std::vector<LeaveOneOutRow> rows;  ///< one per example, in the space's order
  double mean_expression_space = 0, mean_nearest_example = 0, mean_zero_detail = 0;
  std::int64_t pixels = 0;  ///< pixels compared (the same for every example and method)
};

/// Leave-one-out evaluation of an expression space: each example in turn is synthesized from the
/// others through its own markers (stabilized as ExpressionSolver does, one region of all the
/// neutral's markers; `space.regions` must be empty) and compared with its true difference map,
/// beside the zero-detail and nearest-example baselines ("nearest" = least Euclidean distance
/// between stabilized marker coordinates). `details[i]` is example i's difference map (RGB = D,
/// camera space; A = validity when there are 4 channels). Pixels of `region` are compared where
/// every map is valid (A > 0.5), so all methods and examples see the same pixels. Needs at least
/// two examples; throws BadInput on a count mismatch or a map not covering `region`. Sums are
/// formed per row and added in row order: the result does not depend on the thread count.
LeaveOneOutReport leave_one_out(const ExpressionMarkerSpace& space,
                                const std::vector<ConstImageView>& details, const Rect& region);

}  // namespace crease
