// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/capture/rigid_alignment.h"
#include "nodes/mesh/mesh.h"

namespace crease {

/// A mesh vertex and where it must go: a landmark of the generic face matched to a 3D marker.
struct FitLandmark {
  std::string name;        ///< the marker's name, for messages
  int vertex = 0;          ///< index into the mesh's positions
  Eigen::Vector3d target;  ///< the marker, world units
};

struct FaceFitOptions {
  /// Regularisation of the thin-plate deformation (nodes/mesh/thin_plate_spline.h), in world units:
  /// 0 puts every landmark on its marker; larger values bend less and miss the markers more.
  double lambda = 0;
};

struct FaceFit {
  /// The fitted mesh: positions moved; UVs, faces and corners as they were. Normals are dropped
  /// (the deformation makes the generic's wrong; MeshShading recomputes them).
  Mesh mesh;
  SimilarityTransform prealignment;  ///< generic landmarks → markers (Umeyama, with scale)
  double prealignment_rms = 0;       ///< RMS landmark-to-marker distance after the similarity
  double max_landmark_error = 0;     ///< max landmark-to-marker distance after the fit
  int triangles = 0;                 ///< fan triangles compared for flips
  /// Fan triangles whose normal points against the same triangle's normal in the pre-aligned
  /// mesh (negative dot product): the deformation folded the surface there.
  int flipped_triangles = 0;
};

/// Deforms the generic face `mesh` so that its landmark vertices land on their markers, and the
/// rest follows smoothly:
/// 1. similarity pre-alignment: S = fit_similarity(landmark vertices → markers, with scale)
///    applied to every vertex, removing pose and size;
/// 2. a 3D thin-plate spline (φ(r) = r with its affine part and side conditions,
///    nodes/mesh/thin_plate_spline.h) through the residual displacements d_k = marker_k − S(x_k) at
///    the pre-aligned landmarks, added to every pre-aligned vertex: x' = S(x) + f(S(x)).
/// With λ = 0 each landmark lands on its marker (to rounding); markers that are an affine image
/// of the landmarks move every vertex by that affine map exactly.
///
/// Throws BadInput, prefixed by `what`, for a mesh mesh_problem() rejects, fewer than 4
/// landmarks, a vertex index out of range, two landmarks on one vertex or at one place,
/// landmarks all on one plane (the affine part would be undetermined), λ < 0, non-finite
/// markers.
FaceFit fit_face(const Mesh& mesh, const std::vector<FitLandmark>& landmarks,
                 const FaceFitOptions& options, const std::string& what);

}  // namespace crease
