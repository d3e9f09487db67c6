// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace crease {

/// The texel convention of every UV-space map (the bake's output, the renderer's input): an
/// N × N image covering UV [0, 1]², stored top row first like any image, with v UP.
///
/// Texel (i, j) — column i from the left, row j from the TOP — covers u ∈ [i/N, (i+1)/N) and
/// v ∈ (1 − (j+1)/N, 1 − j/N]; its centre is uv = ((i + 0.5)/N, 1 − (j + 0.5)/N). So v = 1 is
/// the top edge of the image, as OBJ UVs and OpenGL textures expect, and UV (u, v) is at the
/// continuous pixel position (x, y) = (u N, (1 − v) N) of the image's pixel convention
/// (nodes/image/rect.h: pixel (i, j) covers [i, i+1) × [j, j+1), centre at (i + 0.5, j + 0.5)).

/// The UV at the centre of texel (i, j) of an N × N layout.
inline Eigen::Vector2d texel_centre_uv(int i, int j, int size) {
  return {(i + 0.5) / size, 1.0 - (j + 0.5) / size};
}

/// The continuous pixel position of UV `uv` in an N × N layout: (u N, (1 − v) N).
inline Eigen::Vector2d uv_to_texel(const Eigen::Vector2d& uv, int size) {
  return {uv.x() * size, (1.0 - uv.y()) * size};
}

}  // namespace crease
