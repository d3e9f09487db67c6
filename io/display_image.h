// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "io/atomic_output.h"
#include "nodes/image/image_view.h"

namespace crease {

/// Writes the first three channels of `pixels` (scene-linear, the working space) through the
/// colour configuration's default display and view (its first display and that display's first
/// view: "ACES 1.0 - SDR Video" on sRGB in the shipped config) as an 8-bit RGB image through
/// `out`, stamped with `command`: what `crease render --png` and the demo's contact sheet show.
/// Alpha is left out: where a render has no mesh (A = 0) its RGB is the environment seen
/// directly, part of the picture rather than a premultiplied colour. Throws BadInput when the
/// configuration has no display.
void write_display_image(AtomicOutput& out, const ConstImageView& pixels,
                         const std::string& command);

}  // namespace crease
