// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

/// The single light of shape from shading as a front end gives it: `light` normalised
/// (camera space: x right, y up, z toward the camera; from the surface toward the light).
/// Throws BadInput naming `what` (the option or parameter) unless it is finite, non-zero and in
/// front of the subject (z > 0).
Eigen::Vector3f given_light(const Eigen::Vector3f& light, const std::string& what);

/// The light estimated from the subject's silhouette `mask` and its shading in the working-space
/// `luminance` (nodes/normals/light_estimation.h), over the luminance's bounds, with an optional
/// one-channel `albedo`. Throws BadInput prefixed by `what` when the subject does not allow it.
Eigen::Vector3f estimated_light(const ConstImageView& luminance, const ConstImageView& mask,
                                const ConstImageView& albedo, const std::string& what);

}  // namespace crease
