// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/thin_plate_spline.h"

#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {

ThinPlateSpline::ThinPlateSpline(const Eigen::MatrixXd& centres, const Eigen::MatrixXd& values,
                                 double lambda) {
  const Eigen::Index n = centres.rows(), k = values.cols();
  if (centres.cols() != 3 || values.rows() != n || n < 4)
    throw_processing("thin-plate spline: needs n ≥ 4 centres (n × 3) and n rows of values");
  mean_ = centres.colwise().mean().transpose();
  const Eigen::MatrixXd shifted = centres.rowwise() - mean_.transpose();
  scale_ = std::sqrt(shifted.rowwise().squaredNorm().mean());
  if (!(scale_ > 0)) throw_processing("thin-plate spline: the centres all coincide");
  centres_ = shifted / scale_;

  // In normalised units Φ is divided by the scale, so λ is too.
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + 4, n + 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) system(i, j) = (centres_.row(i) - centres_.row(j)).norm();
    system(i, i) += lambda / scale_;
    system(i, n) = system(n, i) = 1;
    for (int d = 0; d < 3; ++d) system(i, n + 1 + d) = system(n + 1 + d, i) = centres_(i, d);
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + 4, k);
  rhs.topRows(n) = values;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
  if (!lu.isInvertible())
    throw_processing("thin-plate spline: the system is singular (coplanar or repeated centres)");
  const Eigen::MatrixXd solution = lu.solve(rhs);
  const double residual = (system * solution - rhs).norm(), size = rhs.norm();
  if (!solution.allFinite() || residual > 1e-8 * std::max(size, 1e-300))
    throw_processing(fmt::format(
        "thin-plate spline: the solve is inaccurate (relative residual {:.3g})", residual / size));
  weights_ = solution.topRows(n);
  affine_ = solution.bottomRows(4);
}

Eigen::RowVectorXd ThinPlateSpline::operator()(const Eigen::Vector3d& x) const {
  const Eigen::RowVector3d p = ((x - mean_) / scale_).transpose();
  Eigen::RowVectorXd f = affine_.row(0) + p * affine_.bottomRows(3);
  for (Eigen::Index i = 0; i < centres_.rows(); ++i)
    f += (p - centres_.row(i)).norm() * weights_.row(i);
  return f;
}

}  // namespace crease
