// SPDX-License-Identifier: Apache-2.0
#pragma once

// Generated meshes with analytic parametrisations for the mesh, fit, bake and renderer tests and
// the benchmarks (their synthetic cameras are nodes/camera.h's look_at). Every mesh's UVs are its
// parameters, so a point's uv gives the analytic surface point and derivatives to compare with.

#include <functional>

#include <Eigen/Core>

#include "nodes/camera.h"
#include "nodes/image.h"
#include "nodes/mesh.h"

namespace crease::test {

/// A parametrised surface: uv ∈ [0, 1]² → world point.
using Surface = std::function<Eigen::Vector3d(const Eigen::Vector2d&)>;

/// An n × n grid of quads over `surface`, its UVs mapped affinely into [uv0, uv1] (so several
/// grids can share one layout), corners counter-clockwise in UV (outward normal where the
/// surface's dP/du × dP/dv points out).
Mesh grid_mesh(const Surface& surface, int n, const Eigen::Vector2d& uv0 = {0, 0},
               const Eigen::Vector2d& uv1 = {1, 1});

/// `b` appended to `a` (indices shifted).
void append_mesh(Mesh& a, const Mesh& b);

/// The sphere of `radius` about the origin as P(u, v): φ = 2π(u − 0.5) around +y, θ = π(1 − v)
/// from +y: P = r (sin θ sin φ, cos θ, sin θ cos φ). uv (0.5, 0.5) is the point facing +z, where
/// dP/du points +x and dP/dv +y.
Eigen::Vector3d sphere_point(const Eigen::Vector2d& uv, double radius);

/// A UV sphere: `rings` bands of latitude and `segments` of longitude, quads with triangles at
/// the poles, a UV seam at u = 0/1 (positions shared, UVs not), positions shared at the poles.
Mesh uv_sphere(double radius, int rings, int segments);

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
