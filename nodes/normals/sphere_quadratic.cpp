// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/sphere_quadratic.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace crease {

Eigen::Vector3d minimise_quadratic_on_sphere(const Eigen::Matrix3d& m, const Eigen::Vector3d& c,
                                             const Eigen::Vector3d* guess) {
  // The minimum is the stationary point (M − μI)n = c with μ below M's smallest eigenvalue λ₀.
  // In M's eigenbasis n_i(μ) = β_i/(λ_i − μ) with β = Vᵀc, and |n(μ)| rises from at most 1 at
  // μ = λ₀ − |c| to infinity at λ₀ (when β₀ ≠ 0), so μ is bracketed; safeguarded Newton steps
  // on 1/|n(μ)| − 1, which is nearly linear in μ, find it.
  // The closed-form 3×3 eigensolver (trigonometric eigenvalues, eigenvectors from cross
  // products), three times faster than the iterative QR one, which took half of the
  // refinement's time. Measured against it on 400k matrices, half of them with eigenvalues
  // 1e-9 apart: the minimiser moves by at most 1.2e-6 (where near-equal eigenvalues make it
  // ill-conditioned) and the objective's value by at most 5e-15 relative.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(m);
  const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
  const Eigen::Vector3d beta = eig.eigenvectors().transpose() * c;
  const double norm_c = c.norm();
  if (!(norm_c > 0)) return eig.eigenvectors().col(0);
  auto n_of = [&](double mu) {
    Eigen::Vector3d n;
    for (int i = 0; i < 3; ++i) n[i] = lambda[i] - mu > 0 ? beta[i] / (lambda[i] - mu) : 0.0;
    return n;
  };
  double lo = lambda[0] - norm_c, hi = lambda[0], mu = lo;
  // At the minimum n, (M − μI)n = c gives μ = nᵀMn − cᵀn: from a guess near it, a start near μ.
  if (guess)
    if (const double g = guess->dot(m * *guess) - c.dot(*guess); g > lo && g < hi) mu = g;
  Eigen::Vector3d n = n_of(mu);
  for (int it = 0; it < 60; ++it) {
    const double len = n.norm();
    if (std::abs(len - 1.0) < 1e-13) break;
    (len < 1.0 ? lo : hi) = mu;
    // d|n|/dμ = Σ n_i²/(λ_i − μ) / |n|, so d(1/|n|)/dμ = −Σ n_i²/(λ_i − μ) / |n|³.
    double slope = 0;
    for (int i = 0; i < 3; ++i) slope += n[i] * n[i] / (lambda[i] - mu);
    const double next =
        len > 0 && slope > 0 ? mu + (1.0 / len - 1.0) * len * len * len / slope : lo;
    mu = next > lo && next < hi ? next : 0.5 * (lo + hi);
    n = n_of(mu);
    if (hi - lo <= 1e-15 * (1.0 + std::abs(hi))) break;
  }
  // The hard case (c orthogonal, or nearly, to the first eigenvector): |n| reaches 1 only
  // within rounding of λ₀, and the bracket closes first. The other components are then those
  // at λ₀, and the first takes the rest of the unit length.
  if (const double rest2 = n[1] * n[1] + n[2] * n[2];
      std::abs(n.norm() - 1.0) > 1e-9 && rest2 < 1.0)
    n[0] = (n[0] < 0 || (n[0] == 0 && beta[0] < 0) ? -1.0 : 1.0) * std::sqrt(1.0 - rest2);
  return (eig.eigenvectors() * n).normalized();
}

}  // namespace crease
