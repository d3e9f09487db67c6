// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <vector>

#include "io/colour.h"

namespace crease {

/// One operation of the processor convert_colour() applies, written out so that a program
/// outside OpenColorIO (the lookdev report's JavaScript) can apply the same transform. Every
/// kind acts on RGB; c is the channel (0 to 2) and x its value before the step.
struct ColourStep {
  enum class Kind {
    matrix,  ///< out = M · rgb + offset: `matrix` row-major 3 × 4, the offset last in each row
    clamp,   ///< out_c = min(max(x · scale + offset, lo), hi) (OCIO's Range)
    log,     ///< out_c = log_base(max(x, FLT_MIN)), the smallest normal float
    exp,     ///< out_c = base^x
    /// out_c = f(x) with f(x) = x^gamma_c for x ≥ 0 and, below 0, per `negative`: 0 (clamp),
    /// −f(−x) (mirror) or x (pass).
    power,
    /// The monitor curve with a linear toe (OCIO's ExponentWithLinear): encoded e to linear l,
    /// l = ((e + o_c)/(1 + o_c))^gamma_c above the break e_b = o_c/(gamma_c − 1), e · l_b/e_b
    /// below it (l_b its value at e_b, so value and slope are continuous); `negative` mirror
    /// gives −f(−x) below 0, linear continues the toe through 0.
    mon_curve_to_linear,
    mon_curve_to_encoded,  ///< the inverse of mon_curve_to_linear, with the same break
    aces_glow_10,          ///< ACES 1.0 RRT glow module (gain 0.05, mid 0.08), ACES AP0 RGB
    aces_red_mod_10,       ///< ACES 1.0 RRT red modifier (scale 0.82, pivot 0.03, width 135°)
    aces_dark_to_dim_10,   ///< ACES 1.0 ODT dark-to-dim surround (gamma 0.9811), AP1 luminance
    /// out_c = table_c sampled at `count` points evenly from x0 to x1 and interpolated linearly;
    /// beyond the ends, each end segment's line continued. Operations OCIO applies to each
    /// channel alone with no closed form to write (curves, 1D LUTs) are run through OCIO at the
    /// points and written as this.
    table
  };
  enum class Negative { clamp, mirror, pass, linear };
  Kind kind = Kind::matrix;
  std::array<double, 12> matrix{};
  double scale = 1, offset = 0;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  double base = 10;
  std::array<double, 3> gamma{1, 1, 1};
  std::array<double, 3> curve_offset{0, 0, 0};
  Negative negative = Negative::clamp;
  double x0 = 0, x1 = 1;
  int count = 0;
  /// table: count values of R, then of G, then of B.
  std::vector<float> table;
};

/// Points of each `table` step; with its domain (below) a step's linear interpolation is within
/// 1e-4 relative of OCIO's own evaluation of the ACES 1.0 tone curves.
inline constexpr int kColourTableSize = 8192;

/// The steps that apply `options` (a display/view transform or a colour space conversion) as
/// convert_colour() does, in order; consecutive matrices are multiplied into one. Empty for a
/// copy. std::nullopt when the processor holds an operation no ColourStep kind describes (a 3D
/// LUT, an inverse fixed function, a 1D LUT adjusting hue). A table's domain is the range its
/// input takes over working-space colours whose channels lie within ±`input_limit` (the
/// operations before it applied to a lattice of such colours), so it is exact where those
/// colours go and continues linearly beyond. Throws BadInput as convert_colour() does.
std::optional<std::vector<ColourStep>> colour_program(const ColourConfig& config,
                                                      const ColourTransformOptions& options,
                                                      double input_limit);

}  // namespace crease
