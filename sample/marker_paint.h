// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <vector>

#include "nodes/image/image.h"
#include "sample/face_model.h"

namespace crease::sample {

struct MarkerPaint {
  std::array<double, 3> skin{0.56, 0.36, 0.28};  ///< albedo, ACEScg
  std::array<double, 3> dot{0.05, 0.36, 0.07};   ///< green paint, ACEScg
  double radius = 1.8;                           ///< mm on the subject's face
};

/// The subject's albedo with the markers painted on, as an N × N UV texture
/// (nodes/mesh/uv_layout.h; RGB ACEScg, A = 1): a disc of `paint.radius` mm on the neutral
/// subject's surface around each marker's vertex (through the surface's Jacobian at it, so discs
/// stay round on the face however the UVs stretch), anti-aliased by 4 × 4 samples per texel. The
/// disc's centre is the vertex, so its image is centred on the vertex's projection to within the
/// curvature's bias (≪ 0.1 px).
Image painted_albedo(const std::vector<FaceMarker>& markers, int size,
                     const MarkerPaint& paint = {});

}  // namespace crease::sample
