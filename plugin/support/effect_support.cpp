// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/effect_support.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/image/mask_weight.h"

namespace crease::ofx {

ClipImage fetch_image(const Effect& effect, const char* name, const RenderArgs& args,
                      const std::optional<OfxRectI>& pixels, bool required) {
  const Clip clip = effect.clip(name);
  if (!clip.connected()) {
    if (required) throw_bad_input(fmt::format("the {} input is not connected", name));
    return ClipImage(clip, args.time, nullptr);  // the host's answer for an unconnected clip
  }
  const double par = pixel_aspect_ratio(effect, name);
  const OfxRectD region = pixels ? to_canonical(*pixels, args.scale, par) : OfxRectD{};
  ClipImage image(clip, args.time, pixels ? &region : nullptr);
  if (image.empty() && required)
    throw_bad_input(fmt::format("the {} input has no image at time {}", name, args.time));
  return image;
}

double pixel_aspect_ratio(const Effect& effect, const char* clip) {
  return effect.clip(clip).properties().get_double_or(kOfxImagePropPixelAspectRatio, 1.0);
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

Camera scaled_camera(Camera camera, RenderScale scale) {
  if (scale.x == 1 && scale.y == 1) return camera;
  camera.width = int(std::lround(camera.width * scale.x));
  camera.height = int(std::lround(camera.height * scale.y));
  camera.K.row(0) *= scale.x;
  camera.K.row(1) *= scale.y;
  return camera;
}

int reduction_factor(RenderScale scale) {
  const double inverse = 1.0 / std::min(scale.x, scale.y);
  const int k = int(std::lround(inverse));
  if (k < 1 || std::abs(inverse - k) > 1e-6 || std::abs(scale.x - scale.y) > 1e-9)
    throw_bad_input(fmt::format(
        "render scale {} x {}: this node reads its maps at full resolution and reduces them by "
        "whole factors (scales 1, 1/2, 1/3, ...)",
        scale.x, scale.y));
  return k;
}

std::optional<Image> mask_times_mix(const ConstImageView& mask, double mix, const Rect& region) {
  if (mask.empty() && mix >= 1.0) return std::nullopt;
  Image weight(region, 1);
  mask_weight(weight, mask, region, {float(std::clamp(mix, 0.0, 1.0))});
  return weight;
}

std::optional<OfxRectD> connected_rod(const Effect& effect, const char* name, OfxTime time) {
  const Clip clip = effect.clip(name);
  if (!clip.connected()) return std::nullopt;
  return clip.region_of_definition(time);
}

}  // namespace crease::ofx
