// SPDX-License-Identifier: Apache-2.0
#pragma once

// The sample capture's expressions: four latent parameters z = (brow raise, frown, smile,
// squint), each in [0, 1], drive both the face's motion (so the markers move) and its wrinkles
// (forehead lines, frown lines, crow's feet and nasolabial folds, under-eye lines), so detail
// follows the markers as the method assumes. Motion and wrinkle depth are linear in z: a blend of
// the examples' difference maps with the right weights differs from the blended expression's
// detail only through the normalisation of the normals.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/image/image.h"
#include "nodes/mesh/mesh.h"

namespace crease::sample {

inline constexpr int kLatentCount = 4;
using Latent = Eigen::Matrix<double, kLatentCount, 1>;

/// The latent parameters' names, in z's order: brow_raise, frown, smile, squint.
const std::array<std::string, kLatentCount>& latent_names();

/// What an expression is for: the neutral the differences are taken against, an example of the
/// expression space, or the held-out expression whose detail the demo synthesizes from its
/// markers (and compares with its truth).
enum class ExpressionRole { Neutral, Example, HeldOut };

/// One captured expression: its name, latent parameters and role.
struct SampleExpression {
  std::string name;
  Latent z = Latent::Zero();
  ExpressionRole role = ExpressionRole::Example;
};

/// The capture's expressions: the neutral (z = 0), the four examples (one latent each at 1,
/// named after it), and the held-out expression the demo synthesizes (a mix no example is:
/// z = (0.45, 0, 0.35, 0.2)), in that order.
std::vector<SampleExpression> sample_expressions();

/// How far expression z moves the skin at face-plane position `xy` (mm): x and y along the face
/// plane, z out of it (see expression_mesh).
Eigen::Vector3d expression_displacement(const Latent& z, const Eigen::Vector2d& xy);

/// The wrinkle height at face-plane position `xy` for expression z (mm, out of the surface;
/// grooves are negative).
double wrinkle_height(const Latent& z, const Eigen::Vector2d& xy);

/// Where latent k's wrinkles are (0..1, 1 inside its region): forehead for brow raise, between
/// the brows for frown, the nasolabial folds and outer eye corners for smile, below and beside the
/// eyes for squint. Every wrinkle term of latent k is this envelope times a pattern.
double wrinkle_region(int k, const Eigen::Vector2d& xy);

/// The subject's face in expression z (z = 0: the neutral), on the generic face's grid and UVs:
/// the skin slides over the face by expression_displacement's x and y (so the face's features
/// ride along and the surface never folds) and rises by its z, then subject_from_generic() gives
/// the subject's proportions and pose. Markers are the vertices of face_markers().
Mesh expression_mesh(const Latent& z);

/// Expression z's detail as a difference map over an N × N UV layout (nodes/mesh/uv_layout.h):
/// RGB = D = n − (0, 0, 1) in the generic face's tangent space (nodes/mesh/tangent_frame.h: x along
/// +u, y along +v, z the normal), n the unit normal of the face displaced by the wrinkle height,
/// A = 1 (the face fills the layout). D is what `crease bake` makes of a measured difference
/// and what the renderer's detail map puts on: the ground truth of the demo's detail.
Image detail_map(const Latent& z, int size);

}  // namespace crease::sample
