// SPDX-License-Identifier: Apache-2.0
#pragma once

// Generated meshes with analytic parametrisations for the mesh, fit, bake and renderer tests and
// the benchmarks (their synthetic cameras are nodes/capture/camera.h's look_at). Every mesh's UVs
// are its parameters, so a point's uv gives the analytic surface point and derivatives to compare
// with.

#include <Eigen/Core>

#include "evaluation/parametric_mesh.h"
#include "nodes/capture/camera.h"
#include "nodes/image/image.h"
#include "nodes/mesh/mesh.h"

namespace crease::test {

// Moved to evaluation/parametric_mesh.h (the sample capture builds its meshes with them); the tests
// and benchmarks keep calling them test::...
using ::crease::grid_mesh;
using ::crease::sphere_point;
using ::crease::Surface;
using ::crease::uv_sphere;

/// `b` appended to `a` (indices shifted).
void append_mesh(Mesh& a, const Mesh& b);

/// The cube [−h, h]³ as 6 quads (counter-clockwise seen from outside) on 8 shared positions; each
/// face has its own UV square ([0, 1]², seams on every edge).
Mesh cube_mesh(double half);

/// A face-like height field over [−0.5, 0.5]² seen from +z: a rounded dome with a nose-like bump
/// and a brow ridge, P(u, v) = (u − 0.5, v − 0.5, h(u, v)); dP/du ≈ +x, dP/dv ≈ +y.
Eigen::Vector3d face_point(const Eigen::Vector2d& uv);

/// Whether every pixel within `radius` of (x, y) came back from a bake round trip with full
/// weight (A ≥ 0.999): away from outlines and occlusion edges, where a texel's footprint
/// straddles both sides and the round trip cannot be exact. (x, y) must be `radius` inside.
bool full_weight_around(const Image& back, int x, int y, int radius);

}  // namespace crease::test
