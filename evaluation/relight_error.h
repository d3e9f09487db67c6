// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "nodes/image/image_view.h"

namespace crease {

/// Four relit beauty images (RGBA, scene-linear) of one light compared: the fitted face with no
/// detail, the fitted face with synthesized detail, the true face with its true detail, and the
/// true face without detail. Over the pixels all four cover (A ≥ 0.999), per colour value.
struct RelightError {
  double rmse_no_detail = 0, rmse_synthesized = 0;  ///< against the truth
  /// RMS of what the true detail does to the image (truth − plain), and the RMS difference of
  /// what the synthesized detail does (synthesized − none) from it: the fitted mesh's difference
  /// from the true one cancels out of both.
  double detail_effect_rms = 0, detail_effect_error = 0;
  double truth_mean = 0;
  std::int64_t pixels = 0;
};

/// The comparison over `truth`'s bounds, which every image must cover.
RelightError relight_error(const ConstImageView& none, const ConstImageView& synthesized,
                           const ConstImageView& truth, const ConstImageView& plain);

}  // namespace crease
