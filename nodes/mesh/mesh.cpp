// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/mesh.h"

#include <algorithm>

#include <fmt/format.h>

namespace crease {
namespace {

/// The first corner whose index is outside [0, size), or -1.
int first_out_of_range(const std::vector<int>& indices, std::size_t size) {
  for (std::size_t c = 0; c < indices.size(); ++c)
    if (indices[c] < 0 || std::size_t(indices[c]) >= size) return int(c);
  return -1;
}

template <class Vectors>
int first_not_finite(const Vectors& values) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!values[i].allFinite()) return int(i);
  return -1;
}

}  // namespace

std::vector<int> face_offsets(const Mesh& mesh) {
  std::vector<int> offsets(mesh.face_sizes.size() + 1, 0);
  for (std::size_t f = 0; f < mesh.face_sizes.size(); ++f)
    offsets[f + 1] = offsets[f] + mesh.face_sizes[f];
  return offsets;
}

std::set<std::pair<int, int>> mesh_edges(const Mesh& mesh) {
  std::set<std::pair<int, int>> edges;
  const std::vector<int> offsets = face_offsets(mesh);
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int c = offsets[std::size_t(f)]; c < offsets[std::size_t(f) + 1]; ++c) {
      const int next = c + 1 < offsets[std::size_t(f) + 1] ? c + 1 : offsets[std::size_t(f)];
      const int a = mesh.position_indices[std::size_t(c)];
      const int b = mesh.position_indices[std::size_t(next)];
      edges.emplace(std::min(a, b), std::max(a, b));
    }
  return edges;
}

std::string mesh_problem(const Mesh& mesh) {
  long long corners = 0;
  for (std::size_t f = 0; f < mesh.face_sizes.size(); ++f) {
    if (mesh.face_sizes[f] < 3)
      return fmt::format("face {} has {} corners; a face needs at least 3", f, mesh.face_sizes[f]);
    corners += mesh.face_sizes[f];
  }
  if (corners != mesh.corner_count())
    return fmt::format("the faces have {} corners but {} position indices are given", corners,
                       mesh.corner_count());
  struct Attribute {
    const char* name;
    const std::vector<int>& indices;
    std::size_t size;
    bool optional;
  };
  for (const Attribute& a :
       {Attribute{"position", mesh.position_indices, mesh.positions.size(), false},
        Attribute{"UV", mesh.uv_indices, mesh.uvs.size(), true},
        Attribute{"normal", mesh.normal_indices, mesh.normals.size(), true}}) {
    if (a.optional && a.indices.empty()) continue;
    if (a.indices.size() != mesh.position_indices.size())
      return fmt::format("{} {} indices for {} corners; give one per corner or none",
                         a.indices.size(), a.name, mesh.position_indices.size());
    if (int c = first_out_of_range(a.indices, a.size); c >= 0)
      return fmt::format("corner {} has the {} index {}, outside the {} {}s", c, a.name,
                         a.indices[std::size_t(c)], a.size, a.name);
  }
  if (int i = first_not_finite(mesh.positions); i >= 0)
    return fmt::format("position {} is not finite", i);
  if (int i = first_not_finite(mesh.uvs); i >= 0) return fmt::format("UV {} is not finite", i);
  if (int i = first_not_finite(mesh.normals); i >= 0)
    return fmt::format("normal {} is not finite", i);
  return {};
}

}  // namespace crease
