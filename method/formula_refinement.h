// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>

#include <Eigen/Core>

#include "nodes/image/image_view.h"
#include "nodes/normals/intensity_range.h"
#include "nodes/normals/shape_from_shading_refinement.h"

namespace crease {

/// The formula's normals refined by optimisation as `crease sfs --refine` and the
/// ShapeFromShading node's Refine run it (nodes/normals/shape_from_shading_refinement.h): the
/// closed-form estimate `formula` (four channels, camera space), the photo's working-space
/// `luminance` (an albedo map already divided out), the subject's `mask` (optional), the
/// calibrated `light` and `range` (ambient Imin, albedo scale Imax − Imin). `silhouette` says the
/// mask's outline is the subject's occluding contour, which turns on the contour term at
/// kSilhouetteContourWeight (without a mask it has nothing to act on). A global solve over the
/// luminance's bounds, which `normals` (four channels) must cover; deterministic, and the same
/// bits wherever those bounds lie. Throws what refine_shape_from_shading throws.
struct FormulaRefinement {
  int iterations = SfsRefinementOptions{}.iterations;  ///< at the finest level
  bool silhouette = false;
  std::function<void(const SfsRefinementProgress&)> progress;
};
void refine_formula_normals(const ImageView& normals, const ConstImageView& formula,
                            const ConstImageView& luminance, const ConstImageView& mask,
                            const Eigen::Vector3f& light, const IntensityRange& range,
                            const FormulaRefinement& settings);

}  // namespace crease
