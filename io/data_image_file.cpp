// SPDX-License-Identifier: Apache-2.0
#include "io/data_image_file.h"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "io/colour.h"
#include "nodes/error.h"
#include "nodes/image/copy_channels.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

bool has_channel(const ImageHeader& h, const char* name) {
  return std::find(h.channel_names.begin(), h.channel_names.end(), name) != h.channel_names.end();
}

}  // namespace

std::string window_text(const Rect& r) {
  return fmt::format("{}x{} at ({}, {})", r.width(), r.height(), r.x0, r.y0);
}

void require_same_window(const ImageFile& a, const fs::path& a_path, const ImageFile& b,
                         const fs::path& b_path) {
  if (a.pixels.bounds() != b.pixels.bounds())
    throw_bad_input(fmt::format(
        "{}: covers {} but {} covers {}; the maps must have the same data window (same size "
        "and position)",
        b_path.string(), window_text(b.pixels.bounds()), a_path.string(),
        window_text(a.pixels.bounds())));
}

std::string vector_channels(const ImageHeader& header, const std::string& channels,
                            const fs::path& path) {
  if (!channels.empty()) return channels;
  if (has_channel(header, "R") && has_channel(header, "G") && has_channel(header, "B"))
    return has_channel(header, "A") ? "R,G,B,A" : "R,G,B";
  // Three channels can only be xyz; with more, which is the validity is a guess not to make.
  if (header.channel_names.size() == 3)
    return fmt::format("{}", fmt::join(header.channel_names, ","));
  throw_bad_input(fmt::format(
      "{}: has the channels {} and no R, G, B; say which hold the vectors with --channels "
      "(e.g. N.x,N.y,N.z)",
      path.string(), fmt::join(header.channel_names, ", ")));
}

ImageFile read_vector_image(const fs::path& path, const std::string& channels) {
  const ImageHeader header = read_headers(path).front();
  ImageFile file = read_image(path, {vector_channels(header, channels, path), ""});
  const int n = file.pixels.channels();
  if (n != 3 && n != 4)
    throw_bad_input(fmt::format(
        "{}: the channels {} are {}; a normal or difference map needs 3 (xyz) or 4 (xyz and "
        "validity)",
        path.string(), fmt::join(file.header.channel_names, ","), n));
  if (n == 3) {
    Image rgba(file.pixels.bounds(), 4);
    copy_channels(rgba, file.pixels, rgba.bounds(), {{0, 1, 2, -1}, 1.0f});
    file.pixels = std::move(rgba);
    file.header.channel_names.push_back("A");
    file.header.channel_types.push_back(PixelType::Float);
  }
  return file;
}

Image read_mask_image(const fs::path& path, const Rect& window, const fs::path& for_file) {
  const ImageHeader header = read_headers(path).front();
  if (!header.data_window.contains(window))
    throw_bad_input(fmt::format(
        "{}: the mask covers {} but {} covers {}; the mask must cover the map it masks",
        path.string(), window_text(header.data_window), for_file.string(), window_text(window)));
  return read_image(path, {header.channel_names.front(), ""}).pixels;
}

void require_exr_output(const fs::path& output, std::string_view what) {
  std::string extension = output.extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".exr")
    throw_bad_input(fmt::format("{}: {} are written as float EXR; name the output .exr",
                                output.string(), what));
}

void write_vector_image(AtomicOutput& out, const ConstImageView& pixels, const ImageHeader& like,
                        const std::string& command) {
  const ImageHeader header =
      derived_header(like, {"R", "G", "B", "A"}, ColourConfig::current().data_space());
  WriteOptions options;
  options.type = PixelType::Float;
  options.command = command;
  write_image(out, pixels, header, options);
}

}  // namespace crease
