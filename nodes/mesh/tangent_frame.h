// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cmath>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace crease {

/// Crease's tangent space, the one the bake writes and the renderer reads (world directions):
/// x = T, the unit tangent along +u; y = B, the unit bitangent toward +v; z = N, the unit shading
/// normal out of the surface. This is the "OpenGL" / MikkTSpace convention (Mikkelsen, "Simulation
/// of wrinkled surfaces revisited", 2008): B = sign · N × T, where `sign` is +1 when u, v and the
/// normal turn like x, y and z (the usual, unmirrored layout) and −1 on mirrored UVs, so B always
/// points toward +v. The frame is orthonormal; with sign = −1 it is left-handed.
struct TangentFrame {
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitX();
  Eigen::Vector3d bitangent = Eigen::Vector3d::UnitY();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double sign = 1;

  /// A world vector's tangent-space components (T·v, B·v, N·v). Linear: a difference map's
  /// vectors are not unit and keep their length.
  Eigen::Vector3d to_tangent(const Eigen::Vector3d& world) const {
    return {tangent.dot(world), bitangent.dot(world), normal.dot(world)};
  }
  /// The inverse of to_tangent: x T + y B + z N.
  Eigen::Vector3d to_world(const Eigen::Vector3d& t) const {
    return t.x() * tangent + t.y() * bitangent + t.z() * normal;
  }
};

namespace detail {
/// `v` without its component along the unit `n`, normalised; empty when nothing is left of it.
inline std::optional<Eigen::Vector3d> perpendicular_unit(const Eigen::Vector3d& v,
                                                         const Eigen::Vector3d& n) {
  const Eigen::Vector3d p = v - n * n.dot(v);
  const double length_squared = p.squaredNorm();
  // Relative test: dP/du at 1e-12 of its length off the normal has lost every meaningful digit.
  // (Squared, which spares a square root on every shading point.)
  if (!(length_squared > 1e-24 * v.squaredNorm())) return std::nullopt;
  return p / std::sqrt(length_squared);
}
}  // namespace detail

/// The frame at a surface point from its shading normal and the surface derivatives dP/du, dP/dv
/// (world units per UV unit). The bake calls it per texel with a mesh's interpolated corner
/// normals and accumulated derivatives (nodes/mesh/mesh_shading.h); the renderer calls it per hit
/// with the OpenSubdiv limit normal and limit derivatives, so both see the same frame definition.
///
/// N = normal / |normal| (`normal` must not be zero); T = dP/du with its N component removed
/// (Gram-Schmidt), normalised; sign = +1 when (N × T)·dP/dv ≥ 0, else −1; B = sign · N × T.
/// When dP/du is zero or along N, T is taken from dP/dv instead (T = B × N with B from dP/dv,
/// sign +1), and when both are, T is any unit vector perpendicular to N (sign +1).
/// Inline: the renderer builds one at every ray hit (the preview's best frame 1 % faster).
inline TangentFrame tangent_frame(const Eigen::Vector3d& normal, const Eigen::Vector3d& dp_du,
                                  const Eigen::Vector3d& dp_dv) {
  TangentFrame frame;
  frame.normal = normal.normalized();
  const Eigen::Vector3d& n = frame.normal;
  if (std::optional<Eigen::Vector3d> t = detail::perpendicular_unit(dp_du, n)) {
    frame.tangent = *t;
    const Eigen::Vector3d nt = n.cross(frame.tangent);
    frame.sign = nt.dot(dp_dv) < 0 ? -1.0 : 1.0;
    frame.bitangent = frame.sign * nt;
  } else if (std::optional<Eigen::Vector3d> b = detail::perpendicular_unit(dp_dv, n)) {
    frame.bitangent = *b;
    frame.tangent = b->cross(n);
  } else {
    // Any perpendicular: start from the axis least aligned with n, so the cross is well scaled.
    Eigen::Index axis = 0;
    n.cwiseAbs().minCoeff(&axis);
    frame.tangent = n.cross(Eigen::Vector3d::Unit(axis)).normalized();
    frame.bitangent = n.cross(frame.tangent);
  }
  return frame;
}

/// The derivatives of the affine map that takes a triangle's UVs to its positions.
struct UvDerivatives {
  Eigen::Vector3d dp_du;
  Eigen::Vector3d dp_dv;
};

/// dP/du and dP/dv of the triangle (positions p, UVs uv): with e_k = p_k − p_0 and
/// d_k = uv_k − uv_0, [dP/du dP/dv] = [e_1 e_2] [d_1 d_2]⁻¹. Empty when the UVs are collinear
/// (|det[d_1 d_2]| ≤ 1e-12 |d_1| |d_2|): the triangle has no UV area and no derivatives.
std::optional<UvDerivatives> triangle_uv_derivatives(const std::array<Eigen::Vector3d, 3>& p,
                                                     const std::array<Eigen::Vector2d, 3>& uv);

}  // namespace crease
