// SPDX-License-Identifier: Apache-2.0
#include "nodes/capture/marker_score.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "nodes/image/parallel.h"

namespace crease {

void marker_score(const ImageView& dst, const ConstImageView& src, const Rect& region,
                  const MarkerScoreOptions& options) {
  require_covers(dst, region, "marker score", "destination");
  require_covers(src, region, "marker score", "source");
  if (src.channels() < 3)
    throw_processing(
        fmt::format("marker score: the source has {} channels; it needs R, G, B", src.channels()));
  const auto& m = options.colour;
  const double mean = (double(m[0]) + m[1] + m[2]) / 3;
  const double d[3] = {m[0] - mean, m[1] - mean, m[2] - mean};
  const double norm2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  // A grey marker has no chroma to project on: below 1e-6 of its own level it is noise.
  if (!std::isfinite(norm2) || !(norm2 > 1e-12 * std::max(mean * mean, 1e-12)))
    throw_bad_input(
        fmt::format("marker colour {},{},{}: is grey (or not finite); markers are found "
                    "by their chroma, so the colour must have a hue",
                    m[0], m[1], m[2]));
  const float w[3] = {float(d[0] / norm2), float(d[1] / norm2), float(d[2] / norm2)};
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float* p = src.pixel(x, y);
        dst.pixel(x, y)[0] = w[0] * p[0] + w[1] * p[1] + w[2] * p[2];
      }
  });
}

}  // namespace crease
