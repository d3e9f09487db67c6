// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace crease {

/// A polygon mesh as OBJ files and OpenSubdiv's face-varying topology hold it: faces of any size
/// (the renderer refines quads with Catmull-Clark, so polygons are kept; algorithms that need
/// triangles fan-triangulate them with fan_triangles()).
///
/// - Faces are stored one after another: face f has `face_sizes[f]` corners, the corners of
///   face f + 1 follow those of face f. Corners run counter-clockwise seen from outside, so the
///   right-hand rule gives the normal out of the surface (OBJ's convention).
/// - Every corner has a position index; UV and normal indices are face-varying (a position on a
///   UV seam has one UV per side) and either every corner has one or none does.
/// - UVs: u right, v UP (OBJ's convention; the UV layout image has v = 1 on its top row, see
///   nodes/mesh/uv_layout.h).
struct Mesh {
  std::vector<Eigen::Vector3d> positions;  ///< world units
  std::vector<Eigen::Vector2d> uvs;        ///< (u, v), v up
  std::vector<Eigen::Vector3d> normals;    ///< shading normals, world space, out of the surface
  std::vector<int> face_sizes;             ///< corners per face, each ≥ 3
  std::vector<int> position_indices;       ///< per corner, into positions
  std::vector<int> uv_indices;             ///< per corner into uvs, or empty
  std::vector<int> normal_indices;         ///< per corner into normals, or empty

  int vertex_count() const { return int(positions.size()); }
  int face_count() const { return int(face_sizes.size()); }
  int corner_count() const { return int(position_indices.size()); }
  bool has_uvs() const { return !uv_indices.empty(); }
  bool has_normals() const { return !normal_indices.empty(); }
};

/// The first corner of every face, and the corner count last: face f's corners are
/// [offsets[f], offsets[f + 1]).
std::vector<int> face_offsets(const Mesh& mesh);

/// Every edge of the faces once, as (smaller, larger) position index: each face's consecutive
/// corners, the last back to the first. An edge two faces share appears once.
std::set<std::pair<int, int>> mesh_edges(const Mesh& mesh);

/// What makes `mesh` unusable, in words ("face 12 has 2 corners; a face needs at least 3"), or
/// an empty string when it is consistent: face sizes ≥ 3 summing to the corner count, UV and
/// normal index arrays empty or one per corner, every index in range, every value finite.
/// Readers turn a problem into BadInput, writers into Processing.
std::string mesh_problem(const Mesh& mesh);

}  // namespace crease
