// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "nodes/image/image_view.h"
#include "nodes/normals/intensity_range.h"

namespace crease {

/// What a calibration photo shows, under the subject's light.
enum class CalibrationTarget {
  None,
  Sphere,  ///< a matte sphere with its silhouette: gives Imin and Imax (calibrate_sphere)
  Card,    ///< a grey card facing the light: gives Imax (calibrate_card)
};

/// How a front end asks for Imin and Imax: `crease sfs --range/--calibration...` and the
/// ShapeFromShading effect's range and calibration parameters, so both choose the same numbers.
struct IntensityRangeChoice {
  /// IMIN, IMAX as given; nullopt: the subject's percentiles (intensity_range, inside the mask).
  std::optional<std::array<float, 2>> given;
  CalibrationTarget target = CalibrationTarget::None;
  /// The calibration photo's working-space luminance and its mask (channel 0 > 0.5; required for
  /// a sphere, optional for a card); used only with a target.
  ConstImageView target_luminance, target_mask;
  /// How the front end names its inputs and settings, for the messages and the source text.
  struct Names {
    std::string photo;        ///< the subject's photo ("face.exr", "the Source input")
    std::string target;       ///< the calibration photo
    std::string given;        ///< the given range ("--range 0.1,0.9")
    std::string drop_given;   ///< how to ask for auto ("drop --range")
    std::string target_mask;  ///< the calibration mask's option or input
    std::string subject;      ///< where the percentiles are taken ("the mask m.png", "the image")
  } names;
};

/// The chosen range and where it came from ("face.exr percentiles 1/99, Imax from calibration
/// card card.exr"), for progress lines and metadata.
struct ChosenIntensityRange {
  IntensityRange range;
  std::string source;
};

/// Imin and Imax for the photo's working-space `luminance` (over its bounds) inside `mask`
/// (optional): a sphere gives both; otherwise the percentiles (of luminance / `albedo` when an
/// albedo is given) or the given numbers, with Imax from a card when there is one. `light` is
/// the subject's (and the sphere's) light. Throws BadInput naming the calibration photo when
/// the target cannot be used, or the source when Imax does not exceed Imin.
ChosenIntensityRange choose_intensity_range(const IntensityRangeChoice& choice,
                                            const ConstImageView& luminance,
                                            const ConstImageView& mask,
                                            const ConstImageView& albedo,
                                            const Eigen::Vector3f& light);

/// Whether the choice reads the whole photo (the percentiles do), so that a tiled host must supply
/// all of it for every tile to use the same numbers.
bool reads_whole_photo(const IntensityRangeChoice& choice);

}  // namespace crease
