// SPDX-License-Identifier: Apache-2.0
#include "nodes/capture/rigid_alignment.h"

#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {

namespace {

// Below this ratio of the second to the first singular value of the centred points, the points
// are treated as one line: the rotation about that line would be fixed by rounding noise.
constexpr double kCollinear = 1e-9;

void require_spread(const Eigen::MatrixXd& centred, const std::string& what, const char* role) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  const Eigen::VectorXd& s = svd.singularValues();
  if (!(s(0) > 0) || !(s(1) > kCollinear * s(0)))
    throw_bad_input(fmt::format(
        "{}: the {} rigid markers lie on one line, so they cannot fix the head's rotation; "
        "declare at least 3 rigid markers that are not collinear",
        what, role));
}

}  // namespace

Eigen::MatrixXd SimilarityTransform::apply(const Eigen::MatrixXd& points) const {
  Eigen::MatrixXd out = (scale * (points * rotation.transpose())).eval();
  out.rowwise() += translation.transpose();
  return out;
}

SimilarityTransform fit_similarity(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to,
                                   bool similarity, const std::string& what) {
  const Eigen::Index n = from.rows(), d = from.cols();
  if (to.rows() != n || to.cols() != d)
    throw_bad_input(fmt::format("{}: the two marker sets differ in shape ({}x{} and {}x{})", what,
                                n, d, to.rows(), to.cols()));
  if (d != 2 && d != 3)
    throw_bad_input(fmt::format("{}: markers need 2 or 3 coordinates, not {}", what, d));
  if (n < 3)
    throw_bad_input(
        fmt::format("{}: {} rigid marker{} given; at least 3 that are not collinear are needed",
                    what, n, n == 1 ? "" : "s"));
  if (!from.allFinite() || !to.allFinite())
    throw_bad_input(fmt::format("{}: a rigid marker position is not a finite number", what));

  const Eigen::RowVectorXd mean_from = from.colwise().mean();
  const Eigen::RowVectorXd mean_to = to.colwise().mean();
  const Eigen::MatrixXd x = from.rowwise() - mean_from;
  const Eigen::MatrixXd y = to.rowwise() - mean_to;
  require_spread(x, what, "frame's");
  require_spread(y, what, "reference's");

  // Cross covariance Σ_xy = (1/n) Σ_k y_k x_kᵀ (the 1/n cancels in R; it matters for s).
  const Eigen::MatrixXd cov = (y.transpose() * x) / double(n);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::VectorXd flip = Eigen::VectorXd::Ones(d);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) flip(d - 1) = -1;

  SimilarityTransform t;
  t.rotation = svd.matrixU() * flip.asDiagonal() * svd.matrixV().transpose();
  if (similarity) {
    const double variance_from = x.squaredNorm() / double(n);
    t.scale = svd.singularValues().dot(flip) / variance_from;
    if (!(t.scale > 0))
      throw_bad_input(fmt::format(
          "{}: the rigid markers fit no positive scale (the frame is a mirror image)", what));
  }
  t.translation = (mean_to - t.scale * mean_from * t.rotation.transpose()).transpose();
  return t;
}

Stabilized stabilize(const Markers& frame, const Markers& neutral,
                     const std::vector<std::string>& rigid, bool similarity,
                     const std::string& what) {
  if (frame.dimensions() != neutral.dimensions())
    throw_bad_input(fmt::format("{}: {}D markers cannot be aligned to a {}D neutral", what,
                                frame.dimensions(), neutral.dimensions()));
  const Eigen::MatrixXd from = positions_by_name(frame, rigid, what);
  const Eigen::MatrixXd to = positions_by_name(neutral, rigid, what + " (neutral)");

  Stabilized s;
  s.transform = fit_similarity(from, to, similarity, what);
  s.markers.names = frame.names;
  s.markers.positions = s.transform.apply(frame.positions);
  s.rms_residual = std::sqrt((s.transform.apply(from) - to).squaredNorm() / double(from.rows()));
  return s;
}

}  // namespace crease
