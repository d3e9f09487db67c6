// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace crease {

/// The temporal term of a frame in a sequence: λ |c − c_prev|² added to the cost.
struct TemporalOptions {
  /// λ ≥ 0, in the units of the data term (squared marker units: weights are dimensionless), so
  /// λ = 1 makes a change of 1 in one weight cost as much as a unit of squared marker distance.
  double lambda = 0;
  Eigen::VectorXd previous;  ///< c_{t−1}, one entry per example
};

/// The minimiser of a SimplexLeastSquares problem and what certifies it.
struct SimplexLeastSquaresResult {
  Eigen::VectorXd weights;  ///< c: c_i ≥ 0, Σ c_i = 1
  double residual = 0;      ///< |G − A c|, marker units
  double cost = 0;          ///< |G − A c|² + λ |c − c_prev|²
  /// The KKT multipliers of the problem scaled by ½, so that
  ///   Aᵀ(A c − G) + λ (c − c_prev) + μ·1 − ν = 0,  ν ≥ 0,  ν_i c_i = 0.
  /// ν_i > 0 says how much the cost would rise per unit of weight moved onto example i.
  double sum_multiplier = 0;          ///< μ
  Eigen::VectorXd bound_multipliers;  ///< ν, zero on the support
  int iterations = 0;                 ///< passive-set changes: examples added, dropped or refused
  /// False only if the iteration cap was reached (never observed): the weights are then still
  /// feasible, the best found, and the multipliers show how far from optimal they are.
  bool converged = true;
};

/// Solves  min_c |G − A c|² (+ λ |c − c_prev|²)  s.t.  Σ c_i = 1, c_i ≥ 0:
/// the convex combination of the example configurations (columns of A) nearest to the target G.
/// G inside the examples' convex hull is recovered exactly; outside, it is projected onto the hull.
///
/// Method: a primal active-set method, Lawson and Hanson's NNLS ("Solving Least Squares
/// Problems", 1974, ch. 23, algorithm NNLS) carried over to the simplex. From the best single
/// example, examples with negative bound multipliers ν_j enter the passive set (up to 4 at a time,
/// most negative first; after a step that gains nothing, one at a time as in NNLS), the
/// equality-constrained least squares on the passive set is solved, and a step back to the
/// boundary drops examples whose weight would turn negative. The equality constraint is handled by
/// the Gram matrix H = AᵀA + λI + ρ11ᵀ: on Σc = 1 the added ρ(Σc)² is the constant ρ, so the
/// minimiser is unchanged, while H restricted to a passive set is positive definite exactly when
/// its examples are affinely independent, which the method maintains (an example can only enter
/// when it lies off the affine hull of the passive ones). So duplicate and affinely dependent
/// examples, and more examples than coordinates + 1, need no special case. The Cholesky factor of
/// the passive block is updated by bordering when an example enters and by Givens rotations when
/// one leaves (Golub and Van Loan, Matrix Computations, 4th ed., §6.5), O(k²) per change; AᵀA is
/// formed once per example set.
/// Termination: every step that keeps a newcomer strictly lowers the cost, so a passive set never
/// repeats; a lone newcomer whose pivot or weight is lost to rounding is refused (it cannot lower
/// the cost), and an iteration cap backs that up. Ties go to the lowest index: deterministic.
///
/// The examples are centred on their mean at construction (A c − G = (A − o1ᵀ)c − (G − o) when
/// Σc = 1), which keeps the Gram matrix well conditioned for absolute positions far from the
/// origin.
class SimplexLeastSquares {
 public:
  /// `examples`: one column per example (m ≥ 1), one row per coordinate (the stabilized markers
  /// flattened, e.g. x0 y0 z0 x1 ...). Throws BadInput on an empty or non-finite matrix.
  explicit SimplexLeastSquares(Eigen::MatrixXd examples);

  int examples() const { return int(centred_.cols()); }
  int coordinates() const { return int(centred_.rows()); }

  /// The weights for `target` (coordinates() entries). With `temporal`, its previous weights
  /// (examples() entries, finite) and λ ≥ 0 add the temporal term. Throws BadInput on a wrong
  /// size or a non-finite entry. Safe to call from several threads at once.
  SimplexLeastSquaresResult solve(const Eigen::VectorXd& target,
                                  const TemporalOptions* temporal = nullptr) const;

 private:
  Eigen::MatrixXd centred_;  // A − o1ᵀ
  Eigen::VectorXd origin_;   // o: the mean example
  Eigen::MatrixXd gram_;     // (A − o1ᵀ)ᵀ(A − o1ᵀ)
  double rho_ = 1;           // weight of the (Σc)² term, the scale of the Gram diagonal
};

}  // namespace crease
