// SPDX-License-Identifier: Apache-2.0
#include "method/working_photo.h"

#include <algorithm>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "io/colour.h"
#include "nodes/image/channel_arithmetic.h"
#include "nodes/image/luminance.h"
#include "nodes/image/parallel.h"

namespace crease {

ImageFile read_working_photo(const std::string& path, const std::string& colorspace,
                             const std::string& channels, std::optional<float> saturation,
                             bool clip) {
  ImageFile file = read_image(path, {channels, ""});
  const ColourConfig& config = ColourConfig::current();
  const Rect b = file.pixels.bounds();
  const ImageHeader& h = file.header;
  const bool integer = !h.channel_types.empty() && (h.channel_types[0] == PixelType::UInt8 ||
                                                    h.channel_types[0] == PixelType::UInt16);
  // The top code is found before the colour conversion moves it.
  Image top_code;
  if (integer && clip) {
    top_code = Image(b, 1);
    const int colour = std::min(file.pixels.channels(), 3);
    parallel_rows(b, [&](int y0, int y1) {
      for (int y = y0; y < y1; ++y)
        for (int x = b.x0; x < b.x1; ++x)
          for (int c = 0; c < colour; ++c)
            if (file.pixels.at(x, y, c) >= 1.0f) top_code.at(x, y, 0) = 1;
    });
  }
  ColourTransformOptions transform{input_colourspace(config, h, path, colorspace),
                                   config.working_space(), "", -1};
  for (std::size_t c = 0; c < h.channel_names.size(); ++c)
    if (h.channel_names[c] == "A") transform.alpha_channel = int(c);
  convert_colour(config, file.pixels, file.pixels, b, transform);
  mark_clipped(file.pixels, top_code, saturation);
  return file;
}

void mark_clipped(const ImageView& photo, const ConstImageView& top_code,
                  std::optional<float> saturation) {
  const Rect b = photo.bounds();
  if (!top_code.empty()) require_covers(top_code, b, "mark_clipped", "top-code mask");
  if (top_code.empty() && !saturation) return;
  const int colour = std::min(photo.channels(), 3);
  parallel_rows(b, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = b.x0; x < b.x1; ++x) {
        float* p = photo.pixel(x, y);
        bool lost = !top_code.empty() && top_code.pixel(x, y)[0] > 0;
        for (int c = 0; c < colour && saturation; ++c) lost = lost || p[c] >= *saturation;
        if (lost)
          for (int c = 0; c < colour; ++c) p[c] = std::numeric_limits<float>::quiet_NaN();
      }
  });
}

Image working_luminance(const ConstImageView& colour) {
  Image grey(colour.bounds(), 1);
  LuminanceOptions luma;
  luma.weights = ColourConfig::current().luma();
  luminance(grey, colour, colour.bounds(), luma);
  return grey;
}

std::array<float, 3> working_colour(const ImageHeader& header, const std::string& file,
                                    const std::string& colorspace,
                                    const std::array<float, 3>& stored) {
  const ColourConfig& config = ColourConfig::current();
  Image pixel(Rect::from_size(1, 1), 3);
  for (int c = 0; c < 3; ++c) pixel.at(0, 0, c) = stored[std::size_t(c)];
  convert_colour(
      config, pixel, pixel, pixel.bounds(),
      {input_colourspace(config, header, file, colorspace), config.working_space(), "", -1});
  return {pixel.at(0, 0, 0), pixel.at(0, 0, 1), pixel.at(0, 0, 2)};
}

Image shading_of(const Image& luminance, const ConstImageView& albedo) {
  Image shading = luminance;
  if (!albedo.empty()) divide_channel(shading, albedo, shading.bounds());
  return shading;
}

Image read_photo_mask(const std::string& path, const Rect& need, const std::string& photo_path) {
  Image mask = std::move(read_image(path).pixels);
  const Rect& b = mask.bounds();
  if (!b.contains(need))
    throw_bad_input(
        fmt::format("{}: its pixels [{},{})x[{},{}) do not cover those of {} "
                    "[{},{})x[{},{})",
                    path, b.x0, b.x1, b.y0, b.y1, photo_path, need.x0, need.x1, need.y0, need.y1));
  if (count_above(mask, need, 0.5f) == 0)
    throw_bad_input(fmt::format("{}: selects no pixel of {}", path, photo_path));
  return mask;
}

}  // namespace crease
