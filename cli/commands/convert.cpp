// SPDX-License-Identifier: Apache-2.0
// `crease convert IN -o OUT`: channels, colour space, display view, storage type and layout.
#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "io/colour.h"
#include "io/image_file.h"

namespace crease {
namespace {

struct ConvertOptions {
  std::string input, output;
  std::string from, to, display, view;
  std::string channels, subimage, type, compression;
  bool half = false;
  int tile = 0;
};

void run_convert(const ConvertOptions& o, const CommandContext& context) {
  AtomicOutput out(o.output, {o.input});
  const ColourConfig& config = ColourConfig::current();
  Progress progress("convert", 3, context.quiet);

  ImageFile image = read_image(o.input, {o.channels, o.subimage});
  progress.step(fmt::format("read {}", o.input));

  ImageHeader& header = image.header;
  std::string from = input_colourspace(config, header, o.input, o.from);
  ColourTransformOptions colour{from, from, "", -1};
  std::string display_space;
  if (!o.display.empty()) {
    colour.to = o.display;
    std::vector<std::string> views = config.views(o.display);  // none for an unknown display
    colour.view = o.view.empty() && !views.empty() ? views[0] : o.view;
    display_space = config.display_colourspace(colour.to, colour.view);
  } else if (!o.to.empty()) {
    colour.to = config.resolve(o.to);
  }
  for (std::size_t c = 0; c < header.channel_names.size(); ++c)
    if (header.channel_names[c] == "A") colour.alpha_channel = int(c);
  if (config.is_data(from) && colour.to != from)
    throw_bad_input(
        fmt::format("{}: holds data ({}), which no colour transform may touch; drop "
                    "--to/--display or give --from",
                    o.input, from));
  convert_colour(config, image.pixels, image.pixels, image.pixels.bounds(), colour);
  header.colorspace = colour.view.empty() ? colour.to : display_space;
  progress.step(colour.view.empty()
                    ? fmt::format("colour {} -> {}", from, colour.to)
                    : fmt::format("colour {} -> {} / {}", from, colour.to, colour.view));

  WriteOptions write;
  write.type = o.half ? PixelType::Half
               : o.type.empty()
                   ? (header.channel_types.empty() ? PixelType::Float : header.channel_types[0])
                   : pixel_type_named(o.type, "--type");
  if (write.type == PixelType::Other) write.type = PixelType::Float;
  write.tile_size = o.tile;
  write.compression = o.compression;
  write.command = context.command_line;
  write_image(out, image.pixels, header, write);
  progress.step(fmt::format("wrote {}", o.output));
}

}  // namespace

void add_convert_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* sub = app.add_subcommand(
      "convert", "Copy an image, choosing channels, colour space, storage type and layout");
  sub->add_option("input", o->input, "Input image")->required();
  sub->add_option("-o,--output", o->output, "Output image (format from its extension)")->required();
  sub->add_option("--from,--colorspace", o->from,
                  "Input colour space (default: as the file declares; untagged float is the "
                  "working space ACEScg, untagged 8/16-bit is sRGB texture)");
  sub->add_option("--to", o->to, "Output colour space (default: the input's)");
  sub->add_option("--display", o->display, "Apply a display/view transform to this display")
      ->excludes("--to");
  sub->add_option("--view", o->view, "The view for --display (default: the display's first)")
      ->needs("--display");
  sub->add_option("--channels", o->channels,
                  "Channels or layers to keep, in order: 'N.x,N.y,N.z' or 'N' (default: all)");
  sub->add_option("--subimage", o->subimage, "EXR part by index or name (default: the first)");
  sub->add_flag("--half", o->half, "Store 16-bit half floats");
  sub->add_option("--type", o->type, "Stored type (default: the input's)")
      ->check(CLI::IsMember({"uint8", "uint16", "half", "float"}))
      ->excludes("--half");
  sub->add_option("--tile", o->tile, "Write square tiles of this size (default: scanlines)")
      ->check(kPositive);
  sub->add_option("--compression", o->compression, "Compression, e.g. zip, piz, dwaa:45");
  sub->callback([o, &context] { run_convert(*o, context); });
}

}  // namespace crease
