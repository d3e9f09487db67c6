// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

#include "nodes/capture/camera.h"
#include "nodes/image/image.h"
#include "nodes/normals/intensity_range.h"
#include "nodes/normals/prior_refinement.h"

namespace crease {

/// Shading-based refinement against a prior depth as `crease sfs --prior` and the
/// ShapeFromShading node's PriorDepth input run it (nodes/normals/prior_refinement.h): the
/// photo's working-space `luminance` (an albedo map already divided out), the prior's camera z
/// `prior_depth` (channel 0, the photo's pixels), the photo's `camera` (its K), the calibrated
/// `light` and `range` (ambient Imin, albedo scale Imax − Imin), the albedo window and the
/// iterations. Writes unit normals (image vectors, A = validity) over the luminance's bounds.
/// Throws BadInput prefixed by `what` (naming the inputs) when the camera's image is not the
/// photo's pixels (from 0, 0), the prior depth does not cover them, or the refinement refuses
/// them (no pixel with a prior depth in the mask).
struct PriorShape {
  double albedo_sigma = PriorRefinementOptions{}.albedo_sigma;
  int iterations = PriorRefinementOptions{}.iterations;
  std::function<void(const PriorRefinementProgress&)> progress;
};
void refine_prior_shape(const ImageView& normals, const ImageView& depth,
                        const ConstImageView& luminance, const ConstImageView& prior_depth,
                        const ConstImageView& mask, const Camera& camera,
                        const Eigen::Vector3f& light, const IntensityRange& range,
                        const PriorShape& settings, const std::string& what);

}  // namespace crease
