// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/integrability.h"

namespace crease {

void integrability_system(const PixelDomain& domain, const std::vector<Eigen::Vector3d>& normals,
                          double weight, const std::vector<double>& edge_weights,
                          const Eigen::VectorXd& anchor, const Eigen::VectorXd& target,
                          Eigen::SparseMatrix<double>& a, Eigen::VectorXd& b) {
  const int n = domain.size();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(std::size_t(n) * 9);
  b = anchor.cwiseProduct(target);
  for (int k = 0; k < n; ++k) t.emplace_back(k, k, anchor[k]);
  // r = m_axis + m_z (z_q − z_p): ∂r/∂z_q = m_z, ∂r/∂z_p = −m_z.
  auto edge = [&](int p, int q, int axis) {
    const Eigen::Vector3d m = 0.5 * (normals[p] + normals[q]);
    const double we = edge_weights.empty() ? weight : weight * edge_weights[2 * p + axis];
    const double w = we * m.z() * m.z(), rhs = we * m.z() * m[axis];
    t.emplace_back(p, p, w);
    t.emplace_back(q, q, w);
    t.emplace_back(p, q, -w);
    t.emplace_back(q, p, -w);
    b[q] -= rhs;
    b[p] += rhs;
  };
  for (int k = 0; k < n; ++k) {
    if (int r = domain.right(k); r >= 0) edge(k, r, 0);
    if (int u = domain.up(k); u >= 0) edge(k, u, 1);
  }
  a.resize(n, n);
  a.setFromTriplets(t.begin(), t.end());
}

}  // namespace crease
