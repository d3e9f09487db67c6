#include <cstdlib>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include "io/colour.h"
#include "io/image_file.h"
#include "lookdev/display_lut.h"
#include "nodes/image/image.h"
namespace crease::lookdev {
TEST(Dbg, X) {
  const ColourConfig& config = ColourConfig::current();
  const char* dir = std::getenv("LD");
  int size = std::atoi(std::getenv("N"));
  for (const char* f : {"renders/key/base.exr", "renders/key/blue.exr", "renders/bright/blue.exr"}) {
    ImageFile im = read_image(std::string(dir) + "/" + f, {});
    for (const std::string& display : config.displays())
      for (const std::string& view : config.views(display)) {
        const DisplayLut lut = bake_display_lut(config, display, view, size);
        if (lut.identity) continue;
        fmt::print("{} {} / {}: {:.3f} (x2 {:.3f}, x0.25 {:.3f})\n", f, display, view, display_lut_error(config, lut, im.pixels),
           display_lut_error(config, lut, im.pixels, 1, 2.0f), display_lut_error(config, lut, im.pixels, 1, 0.25f));
      }
  }
}
}
