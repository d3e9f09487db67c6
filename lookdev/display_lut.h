// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <string>
#include <vector>

#include "io/colour.h"
#include "nodes/image/image_view.h"

namespace crease::lookdev {

/// One display/view transform of a colour configuration baked for the HTML report when it cannot
/// be written as steps (colour_program() gives none: a 3D LUT, an inverse fixed function): a 3×3
/// matrix, a per-channel shaper and a 3D lattice interpolated tetrahedrally. The report's
/// JavaScript applies exactly apply_display_lut() below; both approximate the OCIO processor that
/// `crease convert --display D --view V` applies (convert_colour()) to scene-linear working-space
/// RGB (ACEScg in the shipped config).
///
/// 1. y = axes · rgb: the lattice's axes are the view's own linear primaries (for a view that is
///    a matrix and a per-channel encoding, the matrix; see bake_display_lut()), so that a colour
///    whose display channel crosses 0 (out of the display's gamut) lies along a lattice axis
///    rather than across cells.
/// 2. Each y_c to a lattice coordinate in [0, 1], with g(y) = sign(y) · log2(1 + |y| / kOffset):
///      u(y) = (g(clamp(y, −kBottom, kTop)) − g(−kBottom)) / (g(kTop) − g(−kBottom))
///    evenly spaced in stops for |y| well above kOffset, nearly linear through 0. Its ends: a
///    value below −kBottom is taken as −kBottom, one above kTop as kTop.
/// 3. The lattice holds the view's outputs at the points, display-referred and unclamped (an
///    8-bit display clamps after interpolating, so a clip inside a cell is interpolated as the
///    smooth curve it clips), each rounded to float16 as the report stores them.
///
/// A view whose transform is a copy (a data space such as Raw) is `identity`: no lattice, the
/// shown value is the input clamped to [0, 1], exactly as convert's 8-bit output.
struct DisplayLut {
  static constexpr float kOffset = 1.0f / 16384.0f;  ///< the shaper's linear part (linear units)
  static constexpr float kTop = 128.0f;              ///< the shaper's top (linear units)
  static constexpr float kBottom = 1.0f;             ///< the shaper's bottom is −kBottom
  std::string display, view;
  bool identity = false;
  std::array<float, 9> axes{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< row-major: y_r = axes[0..2] · rgb
  int size = 0;                                          ///< lattice points per axis
  /// size³ RGB outputs; the first axis's index varies slowest:
  /// values[((i · size + j) · size + k) · 3 + c].
  std::vector<float> values;
};

/// Lattice points per axis of the report's views (the measured errors in
/// docs/formats/lookdev.md are for this size).
inline constexpr int kReportLatticeSize = 129;

/// The lattice coordinate u(y) above, in [0, 1].
float display_lut_shaper(float y);

/// Bakes `display`/`view` of `config` with `size` points per axis (≥ 2) by running the lattice
/// points through convert_colour() from the working space. A copy is recognised by its output
/// equalling its input. The axes are measured from the view: its neutral response n(t) (the
/// mean output of grey t, tabulated for t in [2^−5, 4]) is inverted, and column k of the axes is
/// (n⁻¹(output of grey 0.18 + 0.02 · e_k) − n⁻¹(output of grey 0.18)) / 0.02 per output channel,
/// e_k the working space's k-th primary: for a matrix followed by a per-channel encoding that
/// maps grey to grey, exactly the matrix. When n is not increasing there or the measured matrix
/// is singular, the axes are the identity. Throws BadInput for an unknown display or view, as
/// ColourConfig::display_colourspace() does.
DisplayLut bake_display_lut(const ColourConfig& config, const std::string& display,
                            const std::string& view, int size);

/// The display-referred RGB the baked transform gives linear `rgb`, unclamped (identity views:
/// clamped to [0, 1]). Each lattice cell is split into the six tetrahedra that share its
/// diagonal from (0,0,0) to (1,1,1), and the output is the barycentric blend of the tetrahedron's
/// four corners.
std::array<float, 3> apply_display_lut(const DisplayLut& lut, const std::array<float, 3>& rgb);

/// What an 8-bit display shows for a display-referred value: round(clamp(v, 0, 1) · 255).
int display_code(float v);

/// The worst difference, in 8-bit code values before rounding (|255 · (clamp(lut) −
/// clamp(exact))|), between apply_display_lut() and convert_colour() over the first three channels
/// of every `step`-th pixel of `pixels` (rows and columns), each multiplied by `scale` first. The
/// LUT side sees each value rounded to float16, as the report stores a render's pixels;
/// convert_colour() sees it as it is.
double display_lut_error(const ColourConfig& config, const DisplayLut& lut,
                         const ConstImageView& pixels, int step = 1, float scale = 1.0f);

}  // namespace crease::lookdev
