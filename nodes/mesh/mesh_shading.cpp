// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/mesh_shading.h"

#include <cmath>
#include <map>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {
namespace {

/// The angle of triangle (a, b, c) at a, in radians; 0 for a degenerate corner.
double corner_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  return std::atan2(e1.cross(e2).norm(), e1.dot(e2));
}

const Eigen::Vector3d& position(const Mesh& mesh, int corner) {
  return mesh.positions[std::size_t(mesh.position_indices[std::size_t(corner)])];
}

Eigen::Vector3d unit_or_zero(const Eigen::Vector3d& v) {
  const double length = v.norm();
  return length > 0 ? Eigen::Vector3d(v / length) : Eigen::Vector3d::Zero();
}

/// `v` perpendicular to the unit `n`, normalised, or zero when nothing is left of it.
Eigen::Vector3d tangent_part(const Eigen::Vector3d& v, const Eigen::Vector3d& n) {
  return unit_or_zero(v - n * n.dot(v));
}

}  // namespace

std::vector<Eigen::Vector3d> corner_normals(const Mesh& mesh,
                                            const std::vector<MeshTriangle>& triangles) {
  std::vector<Eigen::Vector3d> vertex(mesh.positions.size(), Eigen::Vector3d::Zero());
  for (const MeshTriangle& t : triangles) {
    const Eigen::Vector3d n = unit_or_zero(area_normal(mesh, t));
    for (int k = 0; k < 3; ++k) {
      const int c = t.corners[std::size_t(k)];
      const double angle = corner_angle(position(mesh, c), position(mesh, t.corners[(k + 1) % 3]),
                                        position(mesh, t.corners[(k + 2) % 3]));
      vertex[std::size_t(mesh.position_indices[std::size_t(c)])] += angle * n;
    }
  }
  std::vector<Eigen::Vector3d> corners(std::size_t(mesh.corner_count()));
  for (std::size_t c = 0; c < corners.size(); ++c) {
    Eigen::Vector3d given = mesh.has_normals()
                                ? unit_or_zero(mesh.normals[std::size_t(mesh.normal_indices[c])])
                                : Eigen::Vector3d::Zero();
    corners[c] = given != Eigen::Vector3d::Zero()
                     ? given
                     : unit_or_zero(vertex[std::size_t(mesh.position_indices[c])]);
  }
  return corners;
}

MeshShading::MeshShading(const Mesh& mesh, const std::string& what) {
  if (std::string problem = mesh_problem(mesh); !problem.empty())
    throw_bad_input(fmt::format("{}: {}", what, problem));
  if (!mesh.has_uvs())
    throw_bad_input(fmt::format(
        "{}: the mesh has no texture coordinates (vt); a UV layout defines its tangent space",
        what));
  const std::vector<MeshTriangle> fan = fan_triangles(mesh);
  const std::vector<Eigen::Vector3d> normals = corner_normals(mesh, fan);

  triangles_.resize(fan.size());
  // Corners that share position, UV, normal and UV orientation accumulate into one group; the
  // sums are kept in double until they are normalised and stored.
  struct Sums {
    Eigen::Vector3d dp_du = Eigen::Vector3d::Zero(), dp_dv = Eigen::Vector3d::Zero();
  };
  std::vector<Sums> sums;
  std::map<std::array<int, 4>, int> group_of;
  for (std::size_t i = 0; i < fan.size(); ++i) {
    Triangle& t = triangles_[i];
    std::array<Eigen::Vector3d, 3> p;
    std::array<Eigen::Vector2d, 3> uv;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t c = std::size_t(fan[i].corners[k]);
      p[k] = mesh.positions[std::size_t(mesh.position_indices[c])];
      uv[k] = mesh.uvs[std::size_t(mesh.uv_indices[c])];
    }
    t.face_normal = unit_or_zero(area_normal(mesh, fan[i])).cast<float>();
    const std::optional<UvDerivatives> d = triangle_uv_derivatives(p, uv);
    const Eigen::Vector2d d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
    const int mirrored = d1.x() * d2.y() - d2.x() * d1.y() < 0 ? 1 : 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t c = std::size_t(fan[i].corners[k]);
      const std::array<int, 4> key{mesh.position_indices[c], mesh.uv_indices[c],
                                   mesh.has_normals() ? mesh.normal_indices[c] : -1, mirrored};
      auto [it, inserted] = group_of.emplace(key, int(corners_.size()));
      // The key's normal index (or position, without normals) fixes normals[c] for the group.
      if (inserted) {
        corners_.push_back({p[k].cast<float>(), uv[k].cast<float>(), normals[c].cast<float>(),
                            Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()});
        sums.emplace_back();
      }
      t.corners[k] = it->second;
      if (!d) continue;
      Sums& sum = sums[std::size_t(it->second)];
      const double angle = corner_angle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
      sum.dp_du += angle * tangent_part(d->dp_du, normals[c]);
      sum.dp_dv += angle * tangent_part(d->dp_dv, normals[c]);
    }
  }
  for (std::size_t c = 0; c < corners_.size(); ++c) {
    corners_[c].dp_du = unit_or_zero(sums[c].dp_du).cast<float>();
    corners_[c].dp_dv = unit_or_zero(sums[c].dp_dv).cast<float>();
  }
}

MeshShading::Point MeshShading::evaluate(int t, const Eigen::Vector3d& b) const {
  const Corner &c0 = corner(t, 0), &c1 = corner(t, 1), &c2 = corner(t, 2);
  const auto mix = [&](const auto& v0, const auto& v1, const auto& v2) {
    return (b[0] * v0.template cast<double>() + b[1] * v1.template cast<double>() +
            b[2] * v2.template cast<double>())
        .eval();
  };
  Point point;
  point.position = mix(c0.position, c1.position, c2.position);
  point.uv = mix(c0.uv, c1.uv, c2.uv);
  Eigen::Vector3d n = mix(c0.normal, c1.normal, c2.normal);
  if (!(n.squaredNorm() > 1e-18)) n = triangles_[std::size_t(t)].face_normal.cast<double>();
  point.frame =
      tangent_frame(n, mix(c0.dp_du, c1.dp_du, c2.dp_du), mix(c0.dp_dv, c1.dp_dv, c2.dp_dv));
  return point;
}

}  // namespace crease
