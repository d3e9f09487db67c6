// SPDX-License-Identifier: Apache-2.0
#include "evaluation/angular_error.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "nodes/image/parallel.h"

namespace crease {

namespace {

bool valid(const float* p, int channels) {
  return channels < 4 || p[3] > 0.5f;
}

}  // namespace

AngularErrorStats angular_error(const ConstImageView& estimate, const ConstImageView& truth,
                                const Rect& region, const ConstImageView& mask) {
  require_covers(estimate, region, "angular_error", "estimate");
  require_covers(truth, region, "angular_error", "truth");
  if (!mask.empty()) require_covers(mask, region, "angular_error", "mask");
  if (estimate.channels() < 3 || truth.channels() < 3)
    throw_processing("angular_error: normal maps need three channels");

  // Errors of each row in place, so the median and the ordered sums need no locking.
  std::vector<float> errors(std::size_t(region.area()), -1.0f);
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float* e = estimate.pixel(x, y);
        const float* t = truth.pixel(x, y);
        if (!valid(e, estimate.channels()) || !valid(t, truth.channels())) continue;
        if (!mask.empty() && !(mask.pixel(x, y)[0] > 0.5f)) continue;
        double dot = double(e[0]) * t[0] + double(e[1]) * t[1] + double(e[2]) * t[2];
        double ne = std::sqrt(double(e[0]) * e[0] + double(e[1]) * e[1] + double(e[2]) * e[2]);
        double nt = std::sqrt(double(t[0]) * t[0] + double(t[1]) * t[1] + double(t[2]) * t[2]);
        if (!(ne > 0) || !(nt > 0) || !std::isfinite(dot)) continue;
        double c = std::clamp(dot / (ne * nt), -1.0, 1.0);
        errors[std::size_t(y - region.y0) * region.width() + (x - region.x0)] =
            float(std::acos(c) * 180.0 / std::numbers::pi);
      }
  });

  AngularErrorStats s;
  double sum = 0, sum2 = 0, below5 = 0;
  std::vector<float> kept;
  kept.reserve(errors.size());
  for (float e : errors)
    if (e >= 0) {
      kept.push_back(e);
      sum += e;
      sum2 += double(e) * e;
      below5 += e < 5.0f;
      s.max_deg = std::max(s.max_deg, double(e));
    }
  s.pixels = std::int64_t(kept.size());
  if (kept.empty()) return s;
  s.mean_deg = sum / double(kept.size());
  s.rms_deg = std::sqrt(sum2 / double(kept.size()));
  s.within_5_deg = below5 / double(kept.size());
  auto mid = kept.begin() + std::ptrdiff_t(kept.size() / 2);
  std::nth_element(kept.begin(), mid, kept.end());
  s.median_deg = *mid;
  return s;
}

}  // namespace crease
