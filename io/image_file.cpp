// SPDX-License-Identifier: Apache-2.0
#include "io/image_file.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <limits>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "io/exr_structure.h"
#include "io/input_file.h"
#include "io/png_structure.h"
#include "io/text_list.h"
#include "nodes/error.h"
#include "nodes/image/copy_channels.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

// OpenImageIO 2.4 drops "oiio:" attributes from EXR headers, so Crease keeps its own declaration.
constexpr const char* kColorSpaceAttribute = "crease:ColorSpace";

PixelType pixel_type(OIIO::TypeDesc t) {
  if (t == OIIO::TypeDesc::UINT8) return PixelType::UInt8;
  if (t == OIIO::TypeDesc::UINT16) return PixelType::UInt16;
  if (t == OIIO::TypeDesc::HALF) return PixelType::Half;
  if (t == OIIO::TypeDesc::FLOAT) return PixelType::Float;
  return PixelType::Other;
}

OIIO::TypeDesc type_desc(PixelType t) {
  switch (t) {
    case PixelType::UInt8:
      return OIIO::TypeDesc::UINT8;
    case PixelType::UInt16:
      return OIIO::TypeDesc::UINT16;
    case PixelType::Half:
      return OIIO::TypeDesc::HALF;
    default:
      return OIIO::TypeDesc::FLOAT;
  }
}

std::string join(const std::vector<std::string>& names) {
  return names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "));
}

std::unique_ptr<OIIO::ImageInput> open_input(const fs::path& path) {
  // Image files have no size cap: their headers are checked against their size instead.
  require_input_file(path, "image", std::numeric_limits<std::uintmax_t>::max());
  check_exr_structure(path);
  check_png_structure(path);
  // Only the reader the name implies: by default OpenImageIO offers a file its reader refuses to
  // every other reader in turn (TIFF, DICOM, FITS, …), parsers of bytes nobody meant as their
  // format, whose errors then replace the one that names the real problem.
  static const bool by_name_only = OIIO::attribute("try_all_readers", 0);
  (void)by_name_only;
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) {
    std::string why = OIIO::geterror();
    throw_bad_input(fmt::format("{}: not a readable image ({})", path.string(),
                                why.empty() ? "unknown format" : why));
  }
  return in;
}

// How far a file's codec can shrink its pixels, at most: 1 uncompressed; 4096 for the rest (zlib,
// behind ZIP, ZIPS and PNG, stops near 1032:1, run-length codes and PIZ's Huffman runs below
// that), except DWAA/DWAB, whose DCT then zlib have no such bound (0: not checked).
double max_compression_ratio(const OIIO::ImageSpec& spec) {
  const std::string codec = spec.get_string_attribute("compression");
  if (codec == "none") return 1;
  if (codec.rfind("dwa", 0) == 0) return 0;
  return 4096;
}

// A header whose pixels the file cannot hold, even at its codec's best, is refused before
// anything is allocated for them: such a header costs its claim in memory, and the reader finds
// the file truncated only after that (100000×100000 in 160 KB).
void check_claimed_size(const OIIO::ImageSpec& spec, const fs::path& path) {
  const double ratio = max_compression_ratio(spec);
  std::error_code ec;
  const std::uintmax_t file_bytes = fs::file_size(path, ec);
  if (ratio == 0 || ec) return;
  const double stored = double(spec.width) * double(spec.height) * double(spec.pixel_bytes(true));
  if (stored / ratio > double(file_bytes))
    throw_bad_input(fmt::format(
        "{}: the header claims {}×{} pixels of {} channels ({:.0f} bytes of pixel data), which a "
        "file of {} bytes cannot hold ({})",
        path.string(), spec.width, spec.height, spec.nchannels, stored, file_bytes,
        ratio == 1 ? std::string("it is uncompressed")
                   : fmt::format("its compression shrinks data {:g}:1 at most", ratio)));
}

// OpenImageIO ignores a compression it does not know (the file is written with its default), so
// a typo would pass unnoticed: the names are checked here for the formats whose list is fixed.
void require_known_compression(const std::string& compression, const std::string& format,
                               const std::string& target) {
  if (format != "openexr") return;
  static const std::vector<std::string> kExr{"none",  "rle", "zips", "zip",  "piz",
                                             "pxr24", "b44", "b44a", "dwaa", "dwab"};
  const std::string name = compression.substr(0, compression.find(':'));
  const std::string level = compression.find(':') == std::string::npos
                                ? ""
                                : compression.substr(compression.find(':') + 1);
  const bool known = std::find(kExr.begin(), kExr.end(), name) != kExr.end();
  const bool level_ok =
      compression.find(':') == std::string::npos ||
      ((name == "zip" || name == "zips" || name.rfind("dwa", 0) == 0) &&
       std::all_of(level.begin(), level.end(), [](unsigned char c) { return std::isdigit(c); }) &&
       !level.empty() && level.size() <= 6);
  if (!known || !level_ok)
    throw_bad_input(fmt::format(
        "{}: compression '{}' is not one OpenEXR has ({}; a level after ':' for zip, zips, dwaa "
        "and dwab, e.g. dwaa:45)",
        target, compression, join(kExr)));
}

ImageHeader header_from_spec(const OIIO::ImageSpec& spec, const std::string& format,
                             const fs::path& path) {
  if (spec.deep) throw_bad_input(fmt::format("{}: deep images are not supported", path.string()));
  if (spec.depth > 1)
    throw_bad_input(fmt::format("{}: volume images are not supported", path.string()));
  ImageHeader h;
  h.format = format;
  h.subimage_name = spec.get_string_attribute("oiio:subimagename");
  h.data_window = {spec.x, spec.y, spec.x + spec.width, spec.y + spec.height};
  h.display_window = {spec.full_x, spec.full_y, spec.full_x + spec.full_width,
                      spec.full_y + spec.full_height};
  h.channel_names = spec.channelnames;
  for (int c = 0; c < spec.nchannels; ++c)
    h.channel_types.push_back(pixel_type(spec.channelformat(c)));
  h.tile_width = spec.tile_width;
  h.tile_height = spec.tile_height;
  h.colorspace = spec.get_string_attribute(kColorSpaceAttribute);
  if (h.colorspace.empty()) {
    h.colorspace = spec.get_string_attribute("oiio:ColorSpace");
    // OpenImageIO labels every EXR "Linear", every Radiance HDR "linear" and every Netpbm file
    // (PFM, PGM, PPM) "Rec709" whatever it holds: that is no declaration.
    if ((format == "openexr" && h.colorspace == "Linear") ||
        (format == "hdr" && h.colorspace == "linear") ||
        (format == "pnm" && h.colorspace == "Rec709"))
      h.colorspace.clear();
  }
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    std::string name = p.name().string();
    if (name == kColorSpaceAttribute || name.rfind("oiio:", 0) == 0) continue;
    h.metadata.push_back(p);
  }
  return h;
}

int resolve_subimage(const std::vector<ImageHeader>& headers, const std::string& want,
                     const fs::path& path) {
  if (want.empty()) return 0;
  if (std::all_of(want.begin(), want.end(), [](unsigned char c) { return std::isdigit(c); })) {
    int index = 0;  // an index too large for an int is as absent as any other
    auto [end, ec] = std::from_chars(want.data(), want.data() + want.size(), index);
    if (ec == std::errc() && index < int(headers.size())) return index;
    throw_bad_input(fmt::format("{}: has {} subimage(s); there is no subimage {}", path.string(),
                                headers.size(), want));
  }
  std::vector<std::string> names;
  for (std::size_t i = 0; i < headers.size(); ++i) {
    if (headers[i].subimage_name == want) return int(i);
    names.push_back(headers[i].subimage_name.empty() ? std::to_string(i)
                                                     : headers[i].subimage_name);
  }
  throw_bad_input(fmt::format("{}: no subimage (part) named '{}'; it has {}", path.string(), want,
                              join(names)));
}

// Indices of the requested channels, in request order: exact names first, else layer prefixes.
std::vector<int> resolve_channels(const ImageHeader& h, const std::string& list,
                                  const fs::path& path) {
  std::vector<int> picked;
  if (list.empty()) {
    for (int c = 0; c < int(h.channel_names.size()); ++c) picked.push_back(c);
    return picked;
  }
  for (const std::string_view field : split_list(list)) {
    const std::string name(trim_blanks(field));
    if (!name.empty()) {
      auto exact = std::find(h.channel_names.begin(), h.channel_names.end(), name);
      if (exact != h.channel_names.end()) {
        picked.push_back(int(exact - h.channel_names.begin()));
      } else {
        std::size_t before = picked.size();
        std::string prefix = name + ".";
        for (int c = 0; c < int(h.channel_names.size()); ++c)
          if (h.channel_names[c].rfind(prefix, 0) == 0) picked.push_back(c);
        if (picked.size() == before)
          throw_bad_input(fmt::format("{}: no channel or layer named '{}'; the file has {}",
                                      path.string(), name, join(h.channel_names)));
      }
    }
  }
  if (picked.empty())
    throw_bad_input(fmt::format("{}: the channel list '{}' names no channel", path.string(), list));
  return picked;
}

}  // namespace

const char* to_string(PixelType type) {
  switch (type) {
    case PixelType::UInt8:
      return "uint8";
    case PixelType::UInt16:
      return "uint16";
    case PixelType::Half:
      return "half";
    case PixelType::Float:
      return "float";
    default:
      return "other";
  }
}

PixelType pixel_type_named(const std::string& name, const std::string& what) {
  for (PixelType t : {PixelType::UInt8, PixelType::UInt16, PixelType::Half, PixelType::Float})
    if (name == to_string(t)) return t;
  throw_bad_input(fmt::format(
      "{}: unknown pixel type \"{}\"; expected uint8, uint16, half or float", what, name));
}

ImageHeader derived_header(const ImageHeader& input, std::vector<std::string> channel_names,
                           std::string colorspace) {
  ImageHeader h = input;
  h.channel_types.assign(channel_names.size(), PixelType::Float);
  h.channel_names = std::move(channel_names);
  h.colorspace = std::move(colorspace);
  return h;
}

std::vector<ImageHeader> read_headers(const fs::path& path) {
  auto in = open_input(path);
  std::vector<ImageHeader> headers;
  for (int s = 0; in->seek_subimage(s, 0); ++s)
    headers.push_back(header_from_spec(in->spec(), in->format_name(), path));
  if (headers.empty()) throw_bad_input(fmt::format("{}: holds no image", path.string()));
  return headers;
}

ImageFile read_image(const fs::path& path, const ReadOptions& options) {
  auto in = open_input(path);
  std::vector<ImageHeader> headers;
  for (int s = 0; in->seek_subimage(s, 0); ++s)
    headers.push_back(header_from_spec(in->spec(), in->format_name(), path));
  int subimage = resolve_subimage(headers, options.subimage, path);
  ImageHeader& header = headers[subimage];
  std::vector<int> picked = resolve_channels(header, options.channels, path);

  // Read only the contiguous run of channels that covers the request, then pick from it.
  int first = *std::min_element(picked.begin(), picked.end());
  int last = *std::max_element(picked.begin(), picked.end());
  if (!in->seek_subimage(subimage, 0))
    throw_bad_input(fmt::format("{}: cannot read subimage {}", path.string(), subimage));
  check_claimed_size(in->spec(), path);
  Image run = Image::uninitialized(header.data_window, last - first + 1);
  if (!in->read_image(subimage, 0, first, last + 1, OIIO::TypeDesc::FLOAT, run.data())) {
    std::string why = in->geterror();
    throw_bad_input(fmt::format("{}: cannot read its pixels; the file is truncated or corrupt ({})",
                                path.string(), why.empty() ? "no detail given" : why));
  }

  ImageFile file;
  bool whole_run = int(picked.size()) == run.channels() &&
                   std::is_sorted(picked.begin(), picked.end()) &&
                   std::adjacent_find(picked.begin(), picked.end()) == picked.end();
  if (whole_run) {
    file.pixels = std::move(run);
  } else {
    file.pixels = Image(header.data_window, int(picked.size()));
    CopyChannelsOptions map;
    for (int c : picked) map.source_channel.push_back(c - first);
    copy_channels(file.pixels, run, header.data_window, map);
  }
  std::vector<std::string> names, all = header.channel_names;
  std::vector<PixelType> types, all_types = header.channel_types;
  for (int c : picked) {
    names.push_back(all[c]);
    types.push_back(all_types[c]);
  }
  header.channel_names = std::move(names);
  header.channel_types = std::move(types);
  file.header = std::move(header);
  return file;
}

void write_image(AtomicOutput& out, const ConstImageView& pixels, const ImageHeader& header,
                 const WriteOptions& options) {
  const std::string target = out.target().string();
  auto output = OIIO::ImageOutput::create(target);
  if (!output)
    throw_bad_input(fmt::format("{}: no image format is known for this file name ({})", target,
                                OIIO::geterror()));
  if (int(header.channel_names.size()) != pixels.channels())
    throw_processing(fmt::format("{}: {} channel names for {} channels", target,
                                 header.channel_names.size(), pixels.channels()));

  // Formats without data windows (PNG, JPEG) get the display window, black outside the data.
  ConstImageView data = pixels;
  Image framed;
  bool windows = output->supports("displaywindow") && output->supports("origin");
  if (!windows && data.bounds() != header.display_window) {
    framed = Image(header.display_window, pixels.channels(), 0.0f);
    copy_channels(framed, pixels, intersect(pixels.bounds(), header.display_window));
    data = framed;
  }
  const Rect& dw = data.bounds();
  OIIO::ImageSpec spec(dw.width(), dw.height(), data.channels(), type_desc(options.type));
  spec.x = dw.x0;
  spec.y = dw.y0;
  const Rect& full = windows ? header.display_window : dw;
  spec.full_x = full.x0;
  spec.full_y = full.y0;
  spec.full_width = full.width();
  spec.full_height = full.height();
  spec.channelnames = header.channel_names;
  spec.alpha_channel = -1;
  for (int c = 0; c < data.channels(); ++c)
    if (header.channel_names[c] == "A" || header.channel_names[c] == "Alpha")
      spec.alpha_channel = c;
  for (const OIIO::ParamValue& p : header.metadata)
    spec.attribute(p.name().string(), p.type(), p.data());
  if (!options.compression.empty()) {
    require_known_compression(options.compression, output->format_name(), target);
    spec.attribute("compression", options.compression);
  }
  if (options.tile_size > 0 && output->supports("tiles")) {
    spec.tile_width = spec.tile_height = options.tile_size;
    spec.tile_depth = 1;
  }
  spec.attribute("Software", "Crease " CREASE_VERSION);
  if (!options.command.empty()) spec.attribute("crease:command", options.command);
  if (!header.colorspace.empty()) {
    spec.attribute("oiio:ColorSpace", header.colorspace);
    spec.attribute(kColorSpaceAttribute, header.colorspace);
  }

  const std::string temporary = out.temporary().string();
  // The folder was checked writable, so a refusal here is the format refusing this image.
  if (!output->open(temporary, spec))
    throw_bad_input(fmt::format("{}: the {} format cannot hold this image ({})", target,
                                output->format_name(), output->geterror()));
  const float* origin = data.empty() ? nullptr : data.pixel(dw.x0, dw.y0);
  if (!output->write_image(OIIO::TypeDesc::FLOAT, origin, data.pixel_stride(), data.row_stride()) ||
      !output->close())
    throw_processing(fmt::format("{}: writing failed ({})", target, output->geterror()));
  out.commit();
}

}  // namespace crease
