// SPDX-License-Identifier: Apache-2.0
#include "io/display_image.h"

#include <fmt/format.h>

#include "io/colour.h"
#include "io/image_file.h"
#include "nodes/error.h"

namespace crease {

DisplayView default_display_view() {
  const ColourConfig& config = ColourConfig::current();
  const std::vector<std::string> displays = config.displays();
  if (displays.empty())
    throw_bad_input(fmt::format("{}: the colour configuration has no display to show images on",
                                config.path().string()));
  return {displays[0], config.views(displays[0]).at(0)};
}

Image display_image(const ConstImageView& pixels) {
  const ColourConfig& config = ColourConfig::current();
  const DisplayView dv = default_display_view();
  ColourTransformOptions colour{config.working_space(), dv.display, dv.view, -1};
  Image display(pixels.bounds(), 3);
  for (int y = pixels.bounds().y0; y < pixels.bounds().y1; ++y)
    for (int x = pixels.bounds().x0; x < pixels.bounds().x1; ++x)
      for (int c = 0; c < 3; ++c) display.at(x, y, c) = pixels.pixel(x, y)[c];
  convert_colour(config, display, display, display.bounds(), colour);
  return display;
}

void write_display_image(AtomicOutput& out, const ConstImageView& pixels,
                         const std::string& command) {
  const ColourConfig& config = ColourConfig::current();
  if (config.displays().empty())
    throw_bad_input(
        fmt::format("{}: no display to show {} on", config.path().string(), out.target().string()));
  const DisplayView dv = default_display_view();
  const Image display = display_image(pixels);
  ImageHeader header;
  header.data_window = header.display_window = display.bounds();
  header.channel_names = {"R", "G", "B"};
  header.colorspace = config.display_colourspace(dv.display, dv.view);
  WriteOptions write;
  write.type = PixelType::UInt8;
  write.command = command;
  write_image(out, display, header, write);
}

void write_working_and_display(AtomicOutput& exr, AtomicOutput& png, const ConstImageView& pixels,
                               const std::string& command) {
  ImageHeader header;
  header.data_window = header.display_window = pixels.bounds();
  header.channel_names = {"R", "G", "B"};
  header.colorspace = ColourConfig::current().working_space();
  WriteOptions write;
  write.compression = "zip";
  write.command = command;
  write_image(exr, pixels.channel_range(0, 3), header, write);
  write_display_image(png, pixels, command);
}

}  // namespace crease
