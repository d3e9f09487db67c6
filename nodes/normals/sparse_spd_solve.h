// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>

#include <Eigen/SparseCore>

namespace crease {

/// How the conjugate gradients below are preconditioned.
enum class SpdPreconditioner {
  /// An exact LDLᵀ factor (Eigen's SimplicialLDLT, AMD ordering) of an earlier matrix of the
  /// sequence, recomputed when the last solve needed more than `refactor_after` steps: a matrix
  /// close to the factored one costs a few steps instead of a factorisation. For sequences whose
  /// matrices change little between solves (the Poisson steps of an alternating method).
  kEarlierExactFactor,
  /// An incomplete Cholesky factor of each matrix (Lin & Moré, "Incomplete Cholesky
  /// factorizations with limited memory", SIAM J. Sci. Comput. 1999; Eigen's
  /// IncompleteCholesky, AMD ordering), for sequences whose matrices change too much for an
  /// earlier factor to help and whose exact factors fill in badly. On the 13-point systems of
  /// nodes/normals/prior_refinement.h over 108,682 pixels: the exact factor holds 10.8 M
  /// non-zeros and took 1.9 s, the conjugate gradients with the incomplete one 34–75 steps and
  /// 0.4–0.6 s per solve to the same tolerance.
  kIncompleteFactor,
};

/// Solves a sequence of sparse symmetric positive definite systems A x = b with the same pattern
/// and changing values (the steps of an iterative method) by preconditioned conjugate gradients.
///
/// Each conjugate-gradient step lowers ½xᵀAx − bᵀx, so a solve started from a better x never
/// ends worse than its start. Eigen's sparse kernels run on one thread here (no OpenMP) and the
/// fill-reducing ordering (AMD) is deterministic, so the bits do not depend on the thread count.
class SparseSpdSolver {
 public:
  /// `refactor_after` is kEarlierExactFactor's (see there); the incomplete factor is computed
  /// for every solve.
  explicit SparseSpdSolver(int refactor_after = 25, SpdPreconditioner preconditioner =
                                                        SpdPreconditioner::kEarlierExactFactor);
  ~SparseSpdSolver();
  SparseSpdSolver(const SparseSpdSolver&) = delete;
  SparseSpdSolver& operator=(const SparseSpdSolver&) = delete;

  /// Improves x (the start) until |A x − b| ≤ tolerance · |b| or `max_iterations` steps; returns
  /// the steps taken. Throws a processing error when the factor cannot be computed (a zero
  /// pivot) or x stops being finite. A must be positive definite, which neither factor checks
  /// (the exact one factors indefinite matrices, the incomplete one shifts them): on a direction
  /// along which it is not, the steps stop.
  int solve(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
            int max_iterations, double tolerance);

 private:
  struct Factor;
  std::unique_ptr<Factor> factor_;
  int refactor_after_;
  SpdPreconditioner preconditioner_;
  bool refactor_ = true;
};

}  // namespace crease
