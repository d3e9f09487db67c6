// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include "nodes/image/bilinear_sample.h"
#include "renderer/scene.h"

namespace crease::renderer {

/// `map` at texture coordinate `uv` (u right, v up; nodes/mesh/uv_layout.h's texel convention,
/// generalised to W × H: UV (u, v) is at pixel position (u W, (1 − v) H)), bilinear between texel
/// centres, weighted by validity (nodes' sample_bilinear): `weight` is the validity there, which
/// falls to 0 half a texel beyond the image's edge. UVs are clamped to [0, 1]².
BilinearSample sample_texture(const TextureMap& map, const Eigen::Vector2d& uv);

}  // namespace crease::renderer
