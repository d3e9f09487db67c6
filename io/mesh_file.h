// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>

#include "io/atomic_output.h"
#include "nodes/mesh/mesh.h"

namespace crease {

/// Reads a Wavefront OBJ mesh (through tinyobjloader, after a validating pass, io/obj_scan.h):
/// `v` (x y z, extra w or r g b ignored), `vt` (u v, v up; w ignored), `vn`, and `f` with any
/// corner form (v, v/vt, v//vn, v/vt/vn) and negative (relative) indices. Faces keep their size
/// (polygons are not triangulated); all objects and groups are merged into one mesh, faces in
/// file order; materials, smoothing groups, lines and points are ignored. Coordinates are read
/// correctly rounded, so write_mesh_file() round-trips them exactly.
///
/// Throws BadInput naming the file, and the line for a fault in one (`face.obj:12: ...`): a
/// missing or unreadable file, a truncated or malformed line, an index out of range, a
/// non-numeric coordinate, faces that disagree on having UVs or normals, no faces (the full list
/// is scan_obj()'s).
Mesh read_mesh_file(const std::filesystem::path& path);

/// Writes `mesh` as OBJ through `out` and commits it: `v`, `vt`, `vn` lines with numbers in
/// their shortest round-trip form (io/number_text.h), then one `f` line per face in the form
/// the mesh's attributes need (v, v/vt, v//vn or v/vt/vn). Throws Processing for a mesh that
/// mesh_problem() rejects.
void write_mesh_file(AtomicOutput& out, const Mesh& mesh);

}  // namespace crease
