// SPDX-License-Identifier: Apache-2.0
#include "lookdev/reference.h"

#include <algorithm>

#include "io/display_image.h"
#include "nodes/error.h"
#include "nodes/image/flip.h"
#include "nodes/image/image_error.h"
#include "nodes/image/pixel_difference.h"

namespace crease::lookdev {
namespace {

/// The display-referred RGB of `pixels` over `region`, clamped to [0, 1]: what a monitor is sent.
Image clamped_display(const ConstImageView& pixels, const Rect& region) {
  Image display = display_image(pixels.cropped(region));
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x)
      for (int c = 0; c < 3; ++c) display.at(x, y, c) = std::clamp(display.at(x, y, c), 0.0f, 1.0f);
  return display;
}

}  // namespace

LookdevReference::LookdevReference(const ConstImageView& beauty)
    : beauty_(beauty), display_(clamped_display(beauty, beauty.bounds())) {}

LookdevDifference LookdevReference::compare(const ConstImageView& test,
                                            LookdevDifferenceImages* images) const {
  const Rect region = intersect(beauty_.bounds(), test.bounds());
  if (region.empty()) throw_processing("lookdev: the two images cover no common pixel");
  LookdevDifference d;
  d.relative_rmse = relative_rmse(beauty_, test, region);
  const ConstImageView r = ConstImageView(display_).cropped(region);
  const Image t = clamped_display(test, region);
  d.psnr_db = psnr(r, t, region);
  Image map(region, 1);
  flip(map, r, t, region);
  d.flip_mean = flip_mean(map, region);
  if (images) {
    images->absolute = Image(region, 3);
    absolute_difference(images->absolute, beauty_, test, region);
    images->relative = Image(region, 3);
    relative_difference(images->relative, beauty_, test, region);
    images->flip = std::move(map);
  }
  return d;
}

}  // namespace crease::lookdev
