// SPDX-License-Identifier: Apache-2.0
#include "io/display_image.h"

#include <fmt/format.h>

#include "io/colour.h"
#include "io/image_file.h"
#include "nodes/error.h"
#include "nodes/image/image.h"

namespace crease {

void write_display_image(AtomicOutput& out, const ConstImageView& pixels,
                         const std::string& command) {
  const ColourConfig& config = ColourConfig::current();
  const std::vector<std::string> displays = config.displays();
  if (displays.empty())
    throw_bad_input(
        fmt::format("{}: no display to show {} on", config.path().string(), out.target().string()));
  ColourTransformOptions colour{config.working_space(), displays[0],
                                config.views(displays[0]).at(0), -1};
  Image display(pixels.bounds(), 3);
  for (int y = pixels.bounds().y0; y < pixels.bounds().y1; ++y)
    for (int x = pixels.bounds().x0; x < pixels.bounds().x1; ++x)
      for (int c = 0; c < 3; ++c) display.at(x, y, c) = pixels.pixel(x, y)[c];
  convert_colour(config, display, display, display.bounds(), colour);
  ImageHeader header;
  header.data_window = header.display_window = display.bounds();
  header.channel_names = {"R", "G", "B"};
  header.colorspace = config.display_colourspace(colour.to, colour.view);
  WriteOptions write;
  write.type = PixelType::UInt8;
  write.command = command;
  write_image(out, display, header, write);
}

}  // namespace crease
