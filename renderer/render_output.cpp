// SPDX-License-Identifier: Apache-2.0
#include "renderer/render_output.h"

#include "io/colour.h"
#include "io/image_file.h"

namespace crease::renderer {

Image render_image(const RenderScene& scene, const AovLayout& layout, const RenderOptions& options,
                   const std::function<void(int done, int total)>& on_pass) {
  const Rect image = Rect::from_size(scene.camera().width, scene.camera().height);
  Image pixels(image, layout.channels());
  render(scene, layout, options, image, pixels, on_pass);
  return pixels;
}

void write_render(AtomicOutput& out, const ConstImageView& pixels, const AovLayout& layout,
                  const std::string& command) {
  ImageHeader header;
  header.data_window = header.display_window = pixels.bounds();
  header.channel_names = layout.channel_names();
  header.colorspace = ColourConfig::current().working_space();
  WriteOptions write;
  write.compression = "zip";
  write.command = command;
  write_image(out, pixels, header, write);
}

}  // namespace crease::renderer
