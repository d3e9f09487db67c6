// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/sparse_spd_solve.h"

#include <cmath>

#include <Eigen/SparseCholesky>

#include "nodes/error.h"

namespace crease {

struct SparseSpdSolver::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool analysed = false;
};

SparseSpdSolver::SparseSpdSolver(int refactor_after)
    : factor_(std::make_unique<Factor>()), refactor_after_(refactor_after) {}

SparseSpdSolver::~SparseSpdSolver() = default;

int SparseSpdSolver::solve(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b,
                           Eigen::VectorXd& x, int max_iterations, double tolerance) {
  if (a.rows() == 0) return 0;
  if (refactor_) {
    if (!factor_->analysed) factor_->ldlt.analyzePattern(a);
    factor_->analysed = true;
    factor_->ldlt.factorize(a);
    if (factor_->ldlt.info() != Eigen::Success)
      throw_processing("sparse solve: the matrix is not positive definite");
    refactor_ = false;
  }
  // Preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad, "Iterative methods for
  // sparse linear systems", alg. 9.1).
  Eigen::VectorXd r = b - a * x;
  const double goal = tolerance * b.norm();
  int it = 0;
  if (r.norm() > goal) {
    Eigen::VectorXd z = factor_->ldlt.solve(r), p = z, ap;
    double rz = r.dot(z);
    for (; it < max_iterations && r.norm() > goal; ++it) {
      ap = a * p;
      double pap = p.dot(ap);
      if (!(pap > 0)) break;  // converged to rounding, or A is not definite along p
      double alpha = rz / pap;
      x += alpha * p;
      r -= alpha * ap;
      z = factor_->ldlt.solve(r);
      double rz_next = r.dot(z);
      p = z + (rz_next / rz) * p;
      rz = rz_next;
    }
  }
  if (!x.allFinite()) throw_processing("sparse solve: conjugate gradients diverged");
  refactor_ = it > refactor_after_;
  return it;
}

}  // namespace crease
