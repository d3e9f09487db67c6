// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "nodes/normals/pixel_domain.h"

namespace crease {

/// The discrete integrability of a normal field n and a height field z on a PixelDomain (z in
/// pixel units, camera space: x right, y up). Each pair of 4-neighbours p, q (q to the right of
/// p, or above it) is one edge with residual
///
///   r_pq = m_axis + m_z · (z_q − z_p),   m = (n_p + n_q) / 2,
///
/// zero when the height step is the slope −m_axis/m_z of the edge's mean normal: the n_z-weighted
/// form of the gradient equation (Quéau, Durou & Aujol, "Normal integration: a survey", JMIV
/// 2018), which stays bounded where n_z → 0 at occluding contours, taken at the edge's midpoint
/// so that a smooth surface's own normals leave a residual of second order in the pixel size.
inline double integrability_residual(const Eigen::Vector3d& np, const Eigen::Vector3d& nq, int axis,
                                     double dz) {
  return 0.5 * ((np[axis] + nq[axis]) + (np.z() + nq.z()) * dz);
}

/// Normal equations A z = b of  weight · Σ_edges w_pq r_pq²  +  Σ_k anchor_k (z_k − target_k)²
/// over z with the normals fixed: a weighted graph Laplacian (edge weight weight·w_pq·m_z²) plus
/// the anchor diagonal. `edge_weights` holds w of pixel k's edge to the right at 2k and upward at
/// 2k + 1 (empty: all 1). Every edge of the domain is stored, even with weight 0, so the sparsity
/// pattern depends on the domain alone.
void integrability_system(const PixelDomain& domain, const std::vector<Eigen::Vector3d>& normals,
                          double weight, const std::vector<double>& edge_weights,
                          const Eigen::VectorXd& anchor, const Eigen::VectorXd& target,
                          Eigen::SparseMatrix<double>& a, Eigen::VectorXd& b);

}  // namespace crease
