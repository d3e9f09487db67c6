// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/normals/bilateral_normals.h"
#include "plugin/support/coordinates.h"
#include "plugin/support/params.h"

namespace crease::ofx {

/// The edge-preserving filter of the normals (nodes/normals/bilateral_normals.h) as the
/// ShapeFromShading and PhotometricStereo effects offer it, `crease sfs --denoise` in a
/// compositor: the parameters denoise, denoise_spatial (full-resolution pixels) and denoise_range
/// (degrees), declared in that order.
struct DenoiseParams {
  static void describe(const ParamDefiner& p);
  static bool enabled(const ParamValues& p);
  /// The filter's options at the render scale: the spatial sigma scaled by it, as the command's
  /// sigma is in the image's own pixels.
  static BilateralNormalsOptions options(const ParamValues& p, RenderScale scale);
};

}  // namespace crease::ofx
