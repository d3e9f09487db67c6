// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/sparse_spd_solve.h"

#include <cmath>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include "nodes/error.h"

namespace crease {

struct SparseSpdSolver::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> incomplete;
  bool analysed = false;

  // Computes the factor of `a` (the ordering once: the pattern does not change).
  void factorise(const Eigen::SparseMatrix<double>& a, SpdPreconditioner kind) {
    bool ok;
    if (kind == SpdPreconditioner::kIncompleteFactor) {
      if (!analysed) incomplete.analyzePattern(a);
      incomplete.factorize(a);
      ok = incomplete.info() == Eigen::Success;
    } else {
      if (!analysed) ldlt.analyzePattern(a);
      ldlt.factorize(a);
      ok = ldlt.info() == Eigen::Success;
    }
    analysed = true;
    if (!ok) throw_processing("sparse solve: the matrix is not positive definite");
  }

  Eigen::VectorXd apply(const Eigen::VectorXd& r, SpdPreconditioner kind) const {
    return kind == SpdPreconditioner::kIncompleteFactor ? Eigen::VectorXd(incomplete.solve(r))
                                                        : Eigen::VectorXd(ldlt.solve(r));
  }
};

SparseSpdSolver::SparseSpdSolver(int refactor_after, SpdPreconditioner preconditioner)
    : factor_(std::make_unique<Factor>()),
      refactor_after_(refactor_after),
      preconditioner_(preconditioner) {}

SparseSpdSolver::~SparseSpdSolver() = default;

int SparseSpdSolver::solve(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b,
                           Eigen::VectorXd& x, int max_iterations, double tolerance) {
  if (a.rows() == 0) return 0;
  if (refactor_ || preconditioner_ == SpdPreconditioner::kIncompleteFactor) {
    factor_->factorise(a, preconditioner_);
    refactor_ = false;
  }
  // Preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad, "Iterative methods for
  // sparse linear systems", alg. 9.1).
  Eigen::VectorXd r = b - a * x;
  const double goal = tolerance * b.norm();
  int it = 0;
  if (r.norm() > goal) {
    Eigen::VectorXd z = factor_->apply(r, preconditioner_), p = z, ap;
    double rz = r.dot(z);
    for (; it < max_iterations && r.norm() > goal; ++it) {
      ap = a * p;
      double pap = p.dot(ap);
      if (!(pap > 0)) break;  // converged to rounding, or A is not definite along p
      double alpha = rz / pap;
      x += alpha * p;
      r -= alpha * ap;
      z = factor_->apply(r, preconditioner_);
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
