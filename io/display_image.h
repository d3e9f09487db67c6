// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "io/atomic_output.h"
#include "nodes/image/image.h"
#include "nodes/image/image_view.h"

namespace crease {

/// The colour configuration's default display and view: its first display and that display's
/// first view ("sRGB" and "ACES 1.0 - SDR Video" in the shipped config). Throws BadInput naming
/// the configuration when it has no display.
struct DisplayView {
  std::string display, view;
};
DisplayView default_display_view();

/// The first three channels of `pixels` (scene-linear, the working space) through the default
/// display view: display-referred RGB as the view's transform gives it (not clamped, not
/// quantized), over `pixels`' bounds. Throws as default_display_view() does.
Image display_image(const ConstImageView& pixels);

/// Writes display_image(pixels) as an 8-bit RGB image through `out`, stamped with `command`: what
/// `crease render --png`, `crease lookdev`'s and the demo's contact sheets show. Alpha is left
/// out: where a render has no mesh (A = 0) its RGB is the environment seen directly, part of the
/// picture rather than a premultiplied colour. Throws BadInput when the configuration has no
/// display.
void write_display_image(AtomicOutput& out, const ConstImageView& pixels,
                         const std::string& command);

/// A picture made of renders (a contact sheet) written twice, each stamped with `command`: the
/// first three channels of `pixels` as a zip-compressed float EXR in the working space (ACEScg)
/// through `exr`, and through `png` as write_display_image writes it.
void write_working_and_display(AtomicOutput& exr, AtomicOutput& png, const ConstImageView& pixels,
                               const std::string& command);

}  // namespace crease
