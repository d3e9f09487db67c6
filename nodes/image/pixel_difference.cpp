// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/pixel_difference.h"

#include <cmath>

#include "nodes/error.h"

namespace crease {
namespace {

template <class Op>
void per_channel(const char* name, const ImageView& dst, const ConstImageView& reference,
                 const ConstImageView& test, const Rect& region, Op op) {
  require_covers(dst, region, name, "destination");
  require_covers(reference, region, name, "reference");
  require_covers(test, region, name, "test");
  const int n = dst.channels();
  if (reference.channels() < n || test.channels() < n)
    throw_processing(std::string(name) + ": the sources have fewer channels than the destination");
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) {
      const float* r = reference.pixel(x, y);
      const float* t = test.pixel(x, y);
      float* d = dst.pixel(x, y);
      for (int c = 0; c < n; ++c) d[c] = op(r[c], t[c]);
    }
}

}  // namespace

void absolute_difference(const ImageView& dst, const ConstImageView& reference,
                         const ConstImageView& test, const Rect& region) {
  per_channel("absolute_difference", dst, reference, test, region,
              [](float r, float t) { return std::abs(t - r); });
}

void relative_difference(const ImageView& dst, const ConstImageView& reference,
                         const ConstImageView& test, const Rect& region, float epsilon) {
  if (!(epsilon > 0)) throw_processing("relative_difference: epsilon must be positive");
  per_channel("relative_difference", dst, reference, test, region,
              [epsilon](float r, float t) { return std::abs(t - r) / (std::abs(r) + epsilon); });
}

}  // namespace crease
