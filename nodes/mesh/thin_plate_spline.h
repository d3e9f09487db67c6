// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace crease {

/// A smooth map f: R³ → R^k through values given at scattered centres: the 3D thin-plate
/// (biharmonic) spline of Duchon ("Splines minimizing rotation-invariant semi-norms in Sobolev
/// spaces", 1977), the 3D analogue of Bookstein's 2D thin-plate warps (1989):
///
///   f(x) = Σ_i w_i φ(|x − c_i|) + a_0 + A x,   φ(r) = r,
///
/// φ(r) = r being the fundamental solution of the biharmonic operator in R³, so f minimises the
/// bending energy ∫ Σ_jk |∂²f/∂x_j∂x_k|² among all interpolants. The side conditions Σ w_i = 0
/// and Σ w_i c_iᵀ = 0 keep the energy finite and make the affine part exact: values that are an
/// affine function of the centres are reproduced everywhere, with w = 0.
///
/// Fitting solves [Φ + λI  P; Pᵀ  0] [W; a] = [V; 0], Φ_ij = |c_i − c_j|, P = [1 c_i]. λ = 0
/// interpolates; λ > 0 is the smoothing spline (Wahba, "Spline models for observational data",
/// 1990), trading the values at the centres for less bending; λ is in the centres' units (the
/// value misfit per unit weight).
class ThinPlateSpline {
 public:
  /// `centres` n × 3, `values` n × k. Preconditions, checked by the caller who can name the
  /// inputs (nodes/mesh/face_fit.h does): n ≥ 4 centres, distinct, not all on one plane; λ ≥ 0.
  /// Throws Processing when the system is singular anyway.
  ThinPlateSpline(const Eigen::MatrixXd& centres, const Eigen::MatrixXd& values, double lambda);

  /// f(x), k values.
  Eigen::RowVectorXd operator()(const Eigen::Vector3d& x) const;

 private:
  // Centres are shifted to their mean and scaled to unit RMS radius before solving, which keeps
  // the system well conditioned whatever the units; φ is homogeneous, so this changes only how
  // the weights are scaled.
  Eigen::Vector3d mean_;
  double scale_ = 1;
  Eigen::MatrixXd centres_;  ///< n × 3, normalised
  Eigen::MatrixXd weights_;  ///< n × k
  Eigen::MatrixXd affine_;   ///< 4 × k: a_0 then A (for normalised x)
};

}  // namespace crease
