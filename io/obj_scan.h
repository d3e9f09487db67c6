// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace crease {

/// What the validating pass over an OBJ file's text finds: the coordinates, read correctly
/// rounded, and the size of every face.
///
/// The pass exists because tinyobjloader (2.0rc10) accepts broken files silently: a vertex line
/// with two numbers gets z = 0, a non-numeric coordinate reads as 0, a face index beyond the
/// vertices or before the first (a negative index reaching too far) is kept or becomes −1 with
/// at most a warning, and a two-corner face is dropped. Its number parser also sums digit × 10⁻ᵏ
/// and is not correctly rounded (0.30000000000000004 reads as 0.3000000000000001), so the
/// coordinates come from here (std::from_chars) for an exact round trip; tinyobjloader supplies
/// the faces' indices (read_mesh_file checks that both agree on every face's size).
struct ObjScan {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector2d> uvs;
  std::vector<Eigen::Vector3d> normals;
  std::vector<int> face_sizes;  ///< in file order
  bool faces_have_uvs = false;
  bool faces_have_normals = false;
};

/// Checks every line of `text` (an OBJ file's contents; `file` names it in messages) and throws
/// BadInput "FILE:LINE: problem" for: a `v` line without 3 numbers (x y z, optionally w or
/// r g b), a `vt` without u and v, a `vn` without 3 numbers, a coordinate that is not a finite
/// number; a face with fewer than 3 corners (or more than 255, tinyobjloader's limit), a corner
/// that is not `v`, `v/vt`, `v//vn` or `v/vt/vn` (a line cut mid-way), an index of 0, a negative
/// index reaching before the first element, a positive index beyond the file's elements, corners of
/// one face in different forms, and faces that disagree on having UVs or normals (every face has
/// them or none does). Throws BadInput "FILE: ..." for a file without faces. Other statements (o,
/// g, s, usemtl, mtllib, l, p, ...) and comments are skipped.
ObjScan scan_obj(std::string_view text, const std::string& file);

}  // namespace crease
