// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh_shading.h"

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
  // Corners that share position, UV, normal and UV orientation accumulate into one group.
  std::map<std::array<int, 4>, int> group_of;
  std::vector<std::array<int, 3>> groups(fan.size());
  std::vector<Eigen::Vector3d> sum_du, sum_dv;
  for (std::size_t i = 0; i < fan.size(); ++i) {
    Triangle& t = triangles_[i];
    for (int k = 0; k < 3; ++k) {
      const std::size_t c = std::size_t(fan[i].corners[std::size_t(k)]);
      t.positions[std::size_t(k)] = mesh.positions[std::size_t(mesh.position_indices[c])];
      t.uvs[std::size_t(k)] = mesh.uvs[std::size_t(mesh.uv_indices[c])];
      t.normals[std::size_t(k)] = normals[c];
    }
    t.face_normal = unit_or_zero(area_normal(mesh, fan[i]));
    const std::optional<UvDerivatives> d = triangle_uv_derivatives(t.positions, t.uvs);
    const Eigen::Vector2d d1 = t.uvs[1] - t.uvs[0], d2 = t.uvs[2] - t.uvs[0];
    const int mirrored = d1.x() * d2.y() - d2.x() * d1.y() < 0 ? 1 : 0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t c = std::size_t(fan[i].corners[std::size_t(k)]);
      const std::array<int, 4> key{mesh.position_indices[c], mesh.uv_indices[c],
                                   mesh.has_normals() ? mesh.normal_indices[c] : -1, mirrored};
      auto [it, inserted] = group_of.emplace(key, int(sum_du.size()));
      if (inserted) {
        sum_du.push_back(Eigen::Vector3d::Zero());
        sum_dv.push_back(Eigen::Vector3d::Zero());
      }
      groups[i][std::size_t(k)] = it->second;
      if (!d) continue;
      const Eigen::Vector3d& n = t.normals[std::size_t(k)];
      const double angle =
          corner_angle(t.positions[std::size_t(k)], t.positions[std::size_t((k + 1) % 3)],
                       t.positions[std::size_t((k + 2) % 3)]);
      sum_du[std::size_t(it->second)] += angle * tangent_part(d->dp_du, n);
      sum_dv[std::size_t(it->second)] += angle * tangent_part(d->dp_dv, n);
    }
  }
  for (std::size_t i = 0; i < fan.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      triangles_[i].dp_du[k] = unit_or_zero(sum_du[std::size_t(groups[i][k])]);
      triangles_[i].dp_dv[k] = unit_or_zero(sum_dv[std::size_t(groups[i][k])]);
    }
}

MeshShading::Point MeshShading::evaluate(int t, const Eigen::Vector3d& b) const {
  const Triangle& tri = triangles_[std::size_t(t)];
  Point point;
  point.position = b[0] * tri.positions[0] + b[1] * tri.positions[1] + b[2] * tri.positions[2];
  point.uv = b[0] * tri.uvs[0] + b[1] * tri.uvs[1] + b[2] * tri.uvs[2];
  Eigen::Vector3d n = b[0] * tri.normals[0] + b[1] * tri.normals[1] + b[2] * tri.normals[2];
  if (!(n.norm() > 1e-9)) n = tri.face_normal;
  point.frame = tangent_frame(n, b[0] * tri.dp_du[0] + b[1] * tri.dp_du[1] + b[2] * tri.dp_du[2],
                              b[0] * tri.dp_dv[0] + b[1] * tri.dp_dv[1] + b[2] * tri.dp_dv[2]);
  return point;
}

}  // namespace crease
