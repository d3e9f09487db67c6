// SPDX-License-Identifier: Apache-2.0
#include "method/intensity_range_choice.h"

#include <cmath>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {

ChosenIntensityRange choose_intensity_range(const IntensityRangeChoice& choice,
                                            const ConstImageView& luminance,
                                            const ConstImageView& mask,
                                            const ConstImageView& albedo,
                                            const Eigen::Vector3f& light) {
  const IntensityRangeChoice::Names& names = choice.names;
  const bool sphere = choice.target == CalibrationTarget::Sphere;
  const bool card = choice.target == CalibrationTarget::Card;
  ChosenIntensityRange chosen;
  IntensityRange& range = chosen.range;
  try {
    if (sphere) {
      if (choice.given)
        throw_bad_input(
            fmt::format("a calibration sphere gives both Imin and Imax; {}", names.drop_given));
      if (choice.target_mask.empty())
        throw_bad_input(
            fmt::format("a calibration sphere needs {} (its silhouette)", names.target_mask));
      range = calibrate_sphere(choice.target_luminance, choice.target_mask,
                               choice.target_luminance.bounds(), light);
      chosen.source = fmt::format("calibration sphere {}", names.target);
    } else if (card) {
      range.imax = calibrate_card(choice.target_luminance, choice.target_mask,
                                  choice.target_luminance.bounds());
    }
  } catch (const Error& e) {
    throw_bad_input(fmt::format("{}: {}", names.target, e.what()));
  }
  if (!sphere) {
    const float card_imax = range.imax;
    if (!choice.given) {
      IntensityRangeOptions percentiles;
      percentiles.albedo = albedo;
      range = intensity_range(luminance, mask, luminance.bounds(), percentiles);
      chosen.source = fmt::format("{} percentiles {:g}/{:g}", names.photo,
                                  percentiles.low_percentile, percentiles.high_percentile);
    } else {
      range = {(*choice.given)[0], (*choice.given)[1], 0};
      chosen.source = names.given;
    }
    if (card) {
      range.imax = card_imax;
      chosen.source += fmt::format(", Imax from calibration card {}", names.target);
    }
  }
  if (!std::isfinite(range.imin) || !std::isfinite(range.imax) || !(range.imax > range.imin))
    throw_bad_input(fmt::format(
        "{}: Imax ({}) must exceed Imin ({}){}", chosen.source, range.imax, range.imin,
        !choice.given && choice.target == CalibrationTarget::None
            ? fmt::format(" inside {}: the subject shows no shading there", names.subject)
            : ""));
  return chosen;
}

bool reads_whole_photo(const IntensityRangeChoice& choice) {
  return !choice.given && choice.target != CalibrationTarget::Sphere;
}

}  // namespace crease
