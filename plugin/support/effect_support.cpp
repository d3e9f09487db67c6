// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/effect_support.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease::ofx {

ClipImage fetch_image(const Effect& effect, const char* name, const RenderArgs& args,
                      const std::optional<OfxRectI>& pixels, bool required) {
  const Clip clip = effect.clip(name);
  if (!clip.connected()) {
    if (required) throw_bad_input(fmt::format("the {} input is not connected", name));
    return ClipImage(clip, args.time, nullptr);  // the host's answer for an unconnected clip
  }
  // Pixels are x/par canonical units wide: the host's clip says what its pixels are.
  const double par = clip.properties().get_double_or(kOfxImagePropPixelAspectRatio, 1.0);
  const OfxRectD region = pixels ? to_canonical(*pixels, args.scale, par) : OfxRectD{};
  ClipImage image(clip, args.time, pixels ? &region : nullptr);
  if (image.empty() && required)
    throw_bad_input(fmt::format("the {} input has no image at time {}", name, args.time));
  return image;
}

void require_vectors(const InputPixels& pixels, const char* clip) {
  if (!pixels.empty() && pixels.view().channels() < 3)
    throw_bad_input(fmt::format(
        "the {} input holds one channel; it needs vectors in RGB (or RGBA with A = validity)",
        clip));
}

void require_square_pixels(const ClipImage& image) {
  if (!image.empty() && std::abs(image.pixel_aspect_ratio() - 1.0) > 1e-6)
    throw_bad_input(
        fmt::format("the {} input has a pixel aspect ratio of {}; this node's filter "
                    "radius is in square pixels (resample the input first)",
                    image.clip_name(), image.pixel_aspect_ratio()));
}

Rect covered_region(const Rect& window, std::initializer_list<const ConstImageView*> views) {
  Rect r = window;
  for (const ConstImageView* v : views)
    if (!v->empty()) r = intersect(r, v->bounds());
  return r;
}

int scaled_pixels(double pixels, RenderScale scale) {
  return int(std::lround(pixels * std::min(scale.x, scale.y)));
}

std::optional<Image> mask_times_mix(const ConstImageView& mask, double mix, const Rect& region) {
  if (mask.empty() && mix >= 1.0) return std::nullopt;
  const float m = float(std::clamp(mix, 0.0, 1.0));
  Image weight(region, 1, mask.empty() ? m : 0.0f);
  if (!mask.empty()) {
    const Rect inside = intersect(region, mask.bounds());
    for (int y = inside.y0; y < inside.y1; ++y)
      for (int x = inside.x0; x < inside.x1; ++x)
        weight.at(x, y, 0) = m * std::clamp(mask.pixel(x, y)[0], 0.0f, 1.0f);
  }
  return weight;
}

std::optional<OfxRectD> connected_rod(const Effect& effect, const char* name, OfxTime time) {
  const Clip clip = effect.clip(name);
  if (!clip.connected()) return std::nullopt;
  return clip.region_of_definition(time);
}

}  // namespace crease::ofx
