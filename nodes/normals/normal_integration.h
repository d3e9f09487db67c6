// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

/// Height fields and normal maps, and the discretisation that links them.
///
/// Heights z(x, y) are in pixel units, toward the camera: one unit of z is one pixel's width.
/// A surface z has the camera-space normal N ∝ (−∂z/∂x, −∂z/∂y, 1), with y the camera's (up)
/// axis; since rows run down, ∂z/∂y = z(row − 1) − z(row) as a forward difference.
/// A heights image has one or two channels: channel 0 = z, channel 1 (when present) = validity
/// (1 where z is defined, 0 elsewhere).

/// The unit normal of a surface with gradient (∂z/∂x, ∂z/∂y), camera space.
inline Eigen::Vector3d normal_from_gradient(double zx, double zy) {
  return Eigen::Vector3d(-zx, -zy, 1.0) / std::sqrt(1.0 + zx * zx + zy * zy);
}

struct NormalIntegrationOptions {
  /// Stopping rule of the solver (a sparse LDLᵀ factor refined by conjugate gradients):
  /// relative residual and iteration cap.
  double tolerance = 1e-10;
  int max_iterations = 100;
};

/// Integrates a normal map to a height field by least squares ("Poisson integration"; Horn &
/// Brooks 1986, Frankot & Chellappa 1988 in its Fourier form; Quéau, Durou & Aujol, "Normal
/// integration: a survey", JMIV 2018, for this discrete form on an arbitrary domain).
///
/// The domain is the pixels of `region` where the normal is valid (A > 0.5 when there is an A,
/// finite, n_z > 0) and `mask` (optional, channel 0 > 0.5) is set. Each pair of 4-neighbours in
/// the domain gives one equation, with m the mean of their unit normals:
///   pixel p and the one to its right:  m_z (z_right − z_p) = −m_x,
///   pixel p and the one above it:      m_z (z_above − z_p) = −m_y   (the row above is +1 in y),
/// i.e. the height step is the slope −m_xy/m_z at the edge's midpoint, in the n_z-weighted form
/// that stays bounded at occluding contours (n_z → 0) instead of clipping the slope. The
/// least-squares solution solves a weighted Poisson equation (weights m_z²) with natural
/// (Neumann) boundaries at the domain's edge; each 4-connected component is fixed to mean height
/// 0. Solved by a sparse LDLᵀ factorisation (refined by conjugate gradients). The equations are
/// exact for planes and for spheres (the mean of two radial normals is perpendicular to the
/// chord between their points) and second order in the pixel size for other smooth surfaces;
/// see tests/nodes_sfs_refinement_test.cpp for the measured round-trip tolerances.
///
/// This is a global operation over the domain inside `region`: it is not tile-separable, and a
/// host must pass the whole image as the region. `heights` (one or two channels, see above)
/// receives z, and validity in channel 1 when it has one; pixels outside the domain get z = 0.
void integrate_normals(const ImageView& heights, const ConstImageView& normals,
                       const ConstImageView& mask, const Rect& region,
                       const NormalIntegrationOptions& options = {});

/// The normals of a height field: N from the gradient by central differences, z(x+1) − z(x−1)
/// over 2 and z(row−1) − z(row+1) over 2, where both neighbours have a valid height, one-sided
/// differences where only one has. A height is valid where channel 1 > 0.5 (when present), it is
/// finite and `mask` (optional, channel 0 > 0.5) is set. Neighbours beyond `region` are read
/// (inside the images' bounds), so tiles give the same pixels as the whole. `normals` (four
/// channels) gets RGB = N and A = 1 where the height is valid and has a valid neighbour both
/// horizontally and vertically; A = 0 and RGB = 0 elsewhere in `region`.
void normals_from_heights(const ImageView& normals, const ConstImageView& heights,
                          const ConstImageView& mask, const Rect& region);

}  // namespace crease
