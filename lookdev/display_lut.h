// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <string>
#include <vector>

#include "io/colour.h"
#include "nodes/image/image_view.h"

namespace crease::lookdev {

/// One display/view transform of a colour configuration baked for the HTML report: a per-channel
/// shaper followed by a 3D lattice, interpolated tetrahedrally. The report's JavaScript applies
/// exactly apply_display_lut() below; both approximate the OCIO processor that
/// `crease convert --display D --view V` applies (convert_colour()) on scene-linear working-space
/// RGB (ACEScg in the shipped config).
///
/// The shaper maps a linear value x to a lattice coordinate in [0, 1]:
///   s(x) = (log2(min(max(x, 0), kTop) + kOffset) − log2(kOffset)) / (log2(kTop + kOffset) − log2(kOffset))
/// so that 0 is the lattice's first point and kTop its last; between them the points are spaced
/// evenly in log2(x + kOffset): nearly evenly in stops above kOffset, nearly linearly below it.
/// Its ends: a negative value is taken as 0, and a value above kTop as kTop (every view of the
/// shipped config shows a channel above kTop as it shows kTop, to within the accuracy below).
/// The lattice holds the transform's output unclamped (an 8-bit display clamps after
/// interpolating, so a clip inside a cell is interpolated as the smooth curve it clips).
///
/// A view whose transform is a copy (a data space such as Raw) is `identity`: no lattice, the
/// shown value is the input clamped to [0, 1], exactly as convert's 8-bit output.
struct DisplayLut {
  static constexpr float kOffset = 1.0f / 16384.0f;  ///< the shaper's offset (linear units)
  static constexpr float kTop = 128.0f;             ///< the shaper's top (linear units)
  std::string display, view;
  bool identity = false;
  int size = 0;  ///< lattice points per axis
  /// size³ RGB outputs, display-referred, unclamped, each rounded to the nearest float16 (as the
  /// report stores them); red's index varies slowest:
  /// values[((r · size + g) · size + b) · 3 + c].
  std::vector<float> values;
};

/// The lattice coordinate s(x) above, in [0, 1].
float display_lut_shaper(float x);

/// Bakes `display`/`view` of `config` with `size` points per axis (≥ 2) by running the lattice
/// points' linear values through convert_colour(), from the working space. Throws BadInput for an
/// unknown display or view, as ColourConfig::display_colourspace() does.
DisplayLut bake_display_lut(const ColourConfig& config, const std::string& display,
                            const std::string& view, int size);

/// The display-referred RGB the baked transform gives linear `rgb`, unclamped (identity views:
/// clamped to [0, 1]). Each lattice cell is split into the six tetrahedra that share its
/// diagonal from (0,0,0) to (1,1,1), and the output is the barycentric blend of the tetrahedron's
/// four corners.
std::array<float, 3> apply_display_lut(const DisplayLut& lut, const std::array<float, 3>& rgb);

/// What an 8-bit display shows for a display-referred value: round(clamp(v, 0, 1) · 255).
int display_code(float v);

/// The worst difference, in 8-bit code values before rounding (|255 · (clamp(lut) − clamp(exact))|),
/// between apply_display_lut() and convert_colour() over the first three channels of every
/// `step`-th pixel of `pixels` (rows and columns), each multiplied by `scale` first. The LUT side
/// sees each value rounded to float16, as the report stores a render's pixels; convert_colour()
/// sees it as it is.
double display_lut_error(const ColourConfig& config, const DisplayLut& lut,
                         const ConstImageView& pixels, int step = 1, float scale = 1.0f);

}  // namespace crease::lookdev
