// SPDX-License-Identifier: Apache-2.0
#pragma once

// The sample capture's face, authored procedurally (no scanned or third-party data): a generic
// face surface, the subject whose capture is simulated (the generic under a smooth identity
// warp, so that `crease fit` has work to do) and the markers painted on it.
//
// Face coordinates are millimetres: x toward the front camera's image right, y up, z out of the
// face toward the front camera, the origin at the centre of the head's ellipsoid. The surface
// is a parametrised sheet uv ∈ [0, 1]² → point (u along x, v along y), a height field along z
// over the face plane (x, y) from the top of the forehead (y = 104) down past the chin to the
// neck (y = −130); its UVs are its parameters, so the UV layout is one island filling [0, 1]².

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/mesh/mesh.h"

namespace crease::sample {

/// Quads per side of the generic face's grid: about 1.4 × 1.8 mm each in the face's middle.
inline constexpr int kFaceGrid = 128;

/// Where uv lies on the face's front plane, (x, y) in mm: y = −130 + 234 v, and x = w(y) sin φ
/// with φ = ±70° along u, w(y) the head's half-width at y (its outline: an ellipse above y = 0,
/// broader below down to the jaw), then from below the jaw the neck's. Expressions
/// and wrinkles are defined over these coordinates, so they are the same on the generic, the
/// subject and every expression.
Eigen::Vector2d face_plane_point(const Eigen::Vector2d& uv);

/// The inverse of face_plane_point: the uv at face-plane position `xy` (which must lie on the
/// sheet, |x| ≤ w(y) sin 70°, −130 ≤ y ≤ 104, for a uv in [0, 1]²; x beyond ±w(y) is taken as
/// ±w(y)).
Eigen::Vector2d face_plane_uv(const Eigen::Vector2d& xy);

/// The generic face at uv: the head (an ellipsoid above y = 0, broader below) with the
/// features added along z: eye sockets with the eyeball's bulge under closed lids, the line
/// where the lids meet and the upper lid's crease; brows; a nose with its bridge, rounded tip,
/// alae and nostrils (steep dimples in its underside); cheekbones and the hollows below them;
/// temples; lips with the vermilion border, the mouth line and the philtrum; a chin. Below the
/// jaw line (the chin's underside, the jaw's angle, its back edge toward the ear) the surface
/// turns steeply under to the neck, a column below the head. Smooth (C¹) everywhere.
Eigen::Vector3d generic_face_point(const Eigen::Vector2d& uv);

/// The generic face mesh: a kFaceGrid × kFaceGrid quad grid over generic_face_point
/// (evaluation/parametric_mesh.h's grid_mesh, so vertex (i, j) is j (kFaceGrid + 1) + i).
Mesh generic_face_mesh();

/// The subject's neutral face point for a generic point: a smooth warp (wider, shorter, a fuller
/// nose, turned a little and moved) that no similarity transform undoes.
Eigen::Vector3d subject_from_generic(const Eigen::Vector3d& generic);

/// A painted marker: its name, the grid vertex it sits on (the generic face's landmark for it),
/// and whether it moves only with the head (EXAMPLES.json "rigid").
struct FaceMarker {
  std::string name;
  int vertex = 0;
  bool rigid = false;
};

/// The marker layout: 44 markers over forehead, brows, eyes, cheeks, nose, mouth, jaw and chin,
/// each on the grid vertex nearest its place, all within the stereo cameras' common view.
std::vector<FaceMarker> face_markers();

/// The UV of grid vertex `vertex` (its parameters).
Eigen::Vector2d vertex_uv(int vertex);

}  // namespace crease::sample
