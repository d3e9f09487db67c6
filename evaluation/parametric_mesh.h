// SPDX-License-Identifier: Apache-2.0
#pragma once

// Meshes generated from parametrised surfaces: the sample capture's face and calibration sphere,
// and the tests' and benchmarks' analytic shapes. Every mesh's UVs are its parameters, so a
// point's uv gives the analytic surface point and derivatives to compare with.

#include <functional>

#include <Eigen/Core>

#include "nodes/mesh/mesh.h"

namespace crease {

/// A parametrised surface: uv ∈ [0, 1]² → world point.
using Surface = std::function<Eigen::Vector3d(const Eigen::Vector2d&)>;

/// An n × n grid of quads over `surface`, its UVs mapped affinely into [uv0, uv1] (so several
/// grids can share one layout), corners counter-clockwise in UV (outward normal where the
/// surface's dP/du × dP/dv points out). Vertex (i, j), column i along u and row j along v, is
/// position j (n + 1) + i.
Mesh grid_mesh(const Surface& surface, int n, const Eigen::Vector2d& uv0 = {0, 0},
               const Eigen::Vector2d& uv1 = {1, 1});

/// The sphere of `radius` about the origin as P(u, v): φ = 2π(u − 0.5) around +y, θ = π(1 − v)
/// from +y: P = r (sin θ sin φ, cos θ, sin θ cos φ). uv (0.5, 0.5) is the point facing +z, where
/// dP/du points +x and dP/dv +y.
Eigen::Vector3d sphere_point(const Eigen::Vector2d& uv, double radius);

/// A UV sphere: `rings` bands of latitude and `segments` of longitude, quads with triangles at
/// the poles, a UV seam at u = 0/1 (positions shared, UVs not), positions shared at the poles.
Mesh uv_sphere(double radius, int rings, int segments);

}  // namespace crease
