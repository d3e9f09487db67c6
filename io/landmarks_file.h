// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/atomic_output.h"

namespace crease {

/// A generic face's landmark: the marker it is fitted to and the vertex that carries it.
struct Landmark {
  std::string name;  ///< a marker name (markers are matched by name)
  int vertex = 0;    ///< 0-based: the mesh file's first `v` line is vertex 0
};

/// Reads LANDMARKS.json (docs/formats/landmarks.md): `{"marker_name": vertex_index, ...}`, vertex
/// indices counted from 0 in the order of the mesh's `v` lines (not OBJ's 1-based face indices).
/// Landmarks come sorted by name.
///
/// Throws BadInput naming the file and the JSON path (the landmark's name) of the fault: a
/// missing file or bad JSON (line:column), a document that is not an object or is empty, an
/// index that is not a whole number ≥ 0, an index outside [0, `vertex_count`) of the mesh
/// (`mesh` names it), and a vertex given to two landmarks.
std::vector<Landmark> read_landmarks_file(const std::filesystem::path& path, int vertex_count,
                                          const std::string& mesh);

/// Writes LANDMARKS.json through `out` and commits it, in the order given. Throws Processing for
/// an empty or repeated name or a negative vertex (what the reader would reject).
void write_landmarks_file(AtomicOutput& out, const std::vector<Landmark>& landmarks);

}  // namespace crease
