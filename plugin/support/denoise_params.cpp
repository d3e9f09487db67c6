// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/denoise_params.h"

#include <algorithm>

#include "method/setting_text.h"

namespace crease::ofx {
namespace {

const BoolParam kDenoise{"denoise", "Denoise", setting_text::kDenoise, false};
const DoubleParam kDenoiseSpatial{"denoise_spatial",
                                  "Denoise spatial sigma",
                                  setting_text::kDenoiseSpatial,
                                  BilateralNormalsOptions{}.spatial_sigma,
                                  {0.01, 1000, 0.5, 10}};
const DoubleParam kDenoiseRange{"denoise_range",
                                "Denoise range sigma",
                                setting_text::kDenoiseRange,
                                BilateralNormalsOptions{}.range_sigma_deg,
                                {0, 180, 0, 90}};

}  // namespace

void DenoiseParams::describe(const ParamDefiner& p) {
  p.add(kDenoise);
  p.add(kDenoiseSpatial);
  p.add(kDenoiseRange);
}

bool DenoiseParams::enabled(const ParamValues& p) {
  return p.get(kDenoise);
}

BilateralNormalsOptions DenoiseParams::options(const ParamValues& p, RenderScale scale) {
  BilateralNormalsOptions b;
  b.spatial_sigma = float(p.get(kDenoiseSpatial) * std::min(scale.x, scale.y));
  b.range_sigma_deg = float(p.get(kDenoiseRange));
  return b;
}

}  // namespace crease::ofx
