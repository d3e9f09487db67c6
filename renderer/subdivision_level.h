// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/capture/camera.h"
#include "nodes/mesh/mesh.h"

namespace crease::renderer {

/// The most uniform refinement levels a scene may ask for (each multiplies the faces by 4).
inline constexpr int kMaxSubdivisionLevel = 8;

/// The fewest uniform levels, 1 to kMaxSubdivisionLevel, at which the edges of `mesh` (world
/// units) that `camera` sees project to at most `edge_px` pixels (> 0): each level about halves
/// an edge, so ⌈log2(ℓ / edge_px)⌉ for ℓ the longest projected control edge, in pixels of
/// `camera`'s image. An edge counts when both its ends are in front of the camera and its
/// projection's bounding box meets the image; with none in view, 1. Uniform refinement gives
/// the whole mesh that level, so a mesh that fills the view unevenly (a close-up of one cheek)
/// is refined everywhere as finely as its largest visible edges need.
int level_for_edge_length(const Mesh& mesh, const Camera& camera, double edge_px);

}  // namespace crease::renderer
