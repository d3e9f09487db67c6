// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>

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

/// The frame at a surface point from its shading normal and the surface derivatives dP/du, dP/dv
/// (world units per UV unit). The bake calls it per texel with a mesh's interpolated corner
/// normals and accumulated derivatives (nodes/mesh_shading.h); the renderer calls it per hit with
/// the OpenSubdiv limit normal and limit derivatives, so both see the same frame definition.
///
/// N = normal / |normal| (`normal` must not be zero); T = dP/du with its N component removed
/// (Gram-Schmidt), normalised; sign = +1 when (N × T)·dP/dv ≥ 0, else −1; B = sign · N × T.
/// When dP/du is zero or along N, T is taken from dP/dv instead (T = B × N with B from dP/dv,
/// sign +1), and when both are, T is any unit vector perpendicular to N (sign +1).
TangentFrame tangent_frame(const Eigen::Vector3d& normal, const Eigen::Vector3d& dp_du,
                           const Eigen::Vector3d& dp_dv);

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
