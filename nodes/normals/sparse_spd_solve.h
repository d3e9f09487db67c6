// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>

#include <Eigen/SparseCore>

namespace crease {

/// Solves a sequence of sparse symmetric positive definite systems A x = b with the same pattern
/// and slowly changing values (the steps of an iterative method), by conjugate gradients
/// preconditioned with an exact LDLᵀ factor of an earlier matrix of the sequence. The factor is
/// recomputed when the last solve needed more than `refactor_after` iterations, so a matrix close
/// to the factored one costs a few conjugate-gradient steps instead of a factorisation.
///
/// Each conjugate-gradient step lowers ½xᵀAx − bᵀx, so a solve started from a better x never
/// ends worse than its start. Eigen's sparse kernels run on one thread here (no OpenMP) and the
/// fill-reducing ordering (AMD) is deterministic, so the bits do not depend on the thread count.
class SparseSpdSolver {
 public:
  explicit SparseSpdSolver(int refactor_after = 25);
  ~SparseSpdSolver();
  SparseSpdSolver(const SparseSpdSolver&) = delete;
  SparseSpdSolver& operator=(const SparseSpdSolver&) = delete;

  /// Improves x (the start) until |A x − b| ≤ tolerance · |b| or `max_iterations` steps; returns
  /// the steps taken. Throws a processing error when A is not positive definite.
  int solve(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
            int max_iterations, double tolerance);

 private:
  struct Factor;
  std::unique_ptr<Factor> factor_;
  int refactor_after_;
  bool refactor_ = true;
};

}  // namespace crease
