// SPDX-License-Identifier: Apache-2.0
#include "evaluation/relight_error.h"

#include <algorithm>
#include <cmath>

namespace crease {

RelightError relight_error(const ConstImageView& none, const ConstImageView& synthesized,
                           const ConstImageView& truth, const ConstImageView& plain) {
  const ConstImageView* beauty[] = {&none, &synthesized, &truth, &plain};
  for (const ConstImageView* b : beauty)
    require_covers(*b, truth.bounds(), "relight_error", "image");
  double none_sq = 0, synth_sq = 0, effect_sq = 0, effect_error_sq = 0, sum = 0;
  std::int64_t values = 0;
  for (int y = truth.bounds().y0; y < truth.bounds().y1; ++y)
    for (int x = truth.bounds().x0; x < truth.bounds().x1; ++x) {
      bool covered = true;
      for (const ConstImageView* b : beauty) covered = covered && b->pixel(x, y)[3] >= 0.999f;
      if (!covered) continue;
      for (int c = 0; c < 3; ++c) {
        const double t = truth.pixel(x, y)[c], n = none.pixel(x, y)[c],
                     s = synthesized.pixel(x, y)[c];
        none_sq += (n - t) * (n - t);
        synth_sq += (s - t) * (s - t);
        const double effect = t - plain.pixel(x, y)[c], synthesized_effect = s - n;
        effect_sq += effect * effect;
        effect_error_sq += (synthesized_effect - effect) * (synthesized_effect - effect);
        sum += t;
        ++values;
      }
    }
  const double n = double(std::max<std::int64_t>(values, 1));
  return {std::sqrt(none_sq / n),
          std::sqrt(synth_sq / n),
          std::sqrt(effect_sq / n),
          std::sqrt(effect_error_sq / n),
          sum / n,
          values / 3};
}

}  // namespace crease
