// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "nodes/image/image.h"
#include "nodes/normals/bilateral_normals.h"

namespace crease {

/// `d` unless its sigmas are out of range (positive, the spatial one at most
/// kMaxBilateralRadius, the range one finite): then BadInput naming `what` (the option or
/// argument as its user gave it).
BilateralNormalsOptions checked_denoise(const BilateralNormalsOptions& d, const std::string& what);

/// `normals` (four channels) through the edge-preserving filter of
/// nodes/normals/bilateral_normals.h, over their bounds, as both sfs paths run it last.
void denoise_normals(Image& normals, const BilateralNormalsOptions& d);

}  // namespace crease
