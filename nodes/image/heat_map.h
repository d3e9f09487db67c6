// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <string>

#include "nodes/image/image.h"
#include "nodes/image/image_view.h"

namespace crease {

/// The heat-map colour of `t` in [0, 1] (clamped): display-referred sRGB-encoded RGB in [0, 1],
/// the "magma" colour map (black through purple and red to pale yellow; perceptually uniform and
/// legible in grey, as ꟻLIP's authors show their maps), interpolated linearly between its
/// colours at t = 0, 1/8, …, 1.
std::array<float, 3> heat_colour(float t);

/// dst(x, y, 0..2) = heat_colour(values(x, y, 0)) over `region` (which both must cover): an error
/// map such as flip()'s made into a picture. Throws Processing when `dst` has fewer than three
/// channels or either view does not cover `region`.
void heat_map(const ImageView& dst, const ConstImageView& values, const Rect& region);

/// A heat map with its colour scale: `values`' bounds as heat_map() draws them, and below them a
/// black strip 21·s pixels high (s = clamp(width / 256, 1, 8), the labels' font scale) holding
/// the colour ramp from 0 at the left edge to 1 at the right (6·s pixels high, 2·s from the
/// top) and under it the labels "0", `caption` (centred) and "1" in Crease's bitmap font
/// (nodes/image/bitmap_text.h). Display-referred sRGB-encoded RGB, 3 channels; the strip's rows
/// follow the map's last row. Throws as heat_map() does.
Image heat_map_with_scale(const ConstImageView& values, const std::string& caption);

}  // namespace crease
