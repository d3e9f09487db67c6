// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "nodes/mesh/mesh.h"
#include "renderer/scene.h"

namespace crease::renderer {

/// The most triangles a refined mesh may have: 2^25, ~13 GiB of renderer data at the ~400 bytes
/// a triangle takes (shading records, BVH, the refinement's own), so that a level too high for
/// the mesh is an error naming it rather than a render the machine kills for its memory.
inline constexpr double kMaxRefinedTriangles = 33554432;

/// What makes `subdivision` unusable on `mesh`, in words, or "": mesh_problem()'s faults, a Loop
/// mesh with a face that is not a triangle, a level that would make more than
/// kMaxRefinedTriangles, a crease between positions that share no edge.
std::string subdivision_problem(const Mesh& mesh, const Subdivision& subdivision);

/// The mesh the renderer draws for `mesh` under `subdivision` (scheme None: `mesh` itself).
///
/// OpenSubdiv Far: a TopologyRefiner from the polygons (and the creases' sharpness), refined
/// uniformly `level` times; every vertex of the last level is then moved to its limit position
/// (Far::PrimvarRefiner::Limit) and given the limit normal, the unit cross product of the two
/// limit tangents, turned to agree with the refined faces' orientation (out of the surface for
/// counter-clockwise faces). UVs are face-varying: refined and taken to their limit in the same
/// way, so a UV seam stays a seam and shared edges stay continuous; they are interpolated
/// linearly at the layout's corners only (FVAR_LINEAR_CORNERS_ONLY), smoothly elsewhere.
/// Boundaries: edges and corners interpolated (VTX_BOUNDARY_EDGE_AND_CORNER), so an open face
/// mesh keeps its rim and a valence-2 corner stays put.
///
/// The result holds the refined faces (quads for Catmark, triangles for Loop) with limit
/// positions, limit normals (indexed like the positions) and limit UVs (when `mesh` has UVs).
/// Throws BadInput prefixed by `what` when subdivision_problem() finds a fault.
Mesh subdivide(const Mesh& mesh, const Subdivision& subdivision, const std::string& what);

}  // namespace crease::renderer
