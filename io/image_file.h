// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/paramlist.h>

#include "io/atomic_output.h"
#include "nodes/image/image.h"

namespace crease {

/// How a file stores its samples (what `crease info` reports and what an output may ask for).
enum class PixelType { UInt8, UInt16, Half, Float, Other };
const char* to_string(PixelType type);
/// The type to_string() names ("uint8", "uint16", "half" or "float"). Throws BadInput naming
/// `what` (the option or argument) for any other name.
PixelType pixel_type_named(const std::string& name, const std::string& what);

/// Everything about one subimage (EXR part) of a file except its pixels.
///
/// Windows are in absolute pixel coordinates, x right and y down (see Rect): the data window is
/// where pixels are stored, the display window the frame they belong to; they may differ.
struct ImageHeader {
  std::string format;  ///< OpenImageIO's format name: "openexr", "png", "tiff", ...
  std::string subimage_name;
  Rect data_window;
  Rect display_window;
  std::vector<std::string> channel_names;
  std::vector<PixelType> channel_types;  ///< stored type per channel
  /// The colour space the file declares, as written ("" when it declares none; see
  /// declared_colorspace() for how EXR declarations are found).
  std::string colorspace;
  int tile_width = 0, tile_height = 0;  ///< 0: scanlines
  /// Every other attribute, passed on to outputs (compression, camera matrices, user data...).
  OIIO::ParamValueList metadata;
};

/// A file's pixels (its data window, as float, channels interleaved) with its header.
struct ImageFile {
  ImageHeader header;
  Image pixels;
};

struct ReadOptions {
  /// Comma-separated channels to read, in the order given: exact names ("N.x,N.y,N.z") or layer
  /// names ("N", every channel "N.*" in file order). Empty: every channel.
  std::string channels;
  /// Which subimage (EXR part): an index, or a part name. Empty: the first.
  std::string subimage;
};

/// The header of an output computed from `input`: its windows and metadata, with new channels
/// and colour space (e.g. {"R","G","B","A"} and the data space for a normal map).
ImageHeader derived_header(const ImageHeader& input, std::vector<std::string> channel_names,
                           std::string colorspace);

/// The headers of every subimage of `path`. Throws BadInput naming the file when it is missing,
/// unreadable or not an image.
std::vector<ImageHeader> read_headers(const std::filesystem::path& path);

/// Reads pixels as float. Throws BadInput naming the file for a missing, truncated or corrupt
/// file, and for a channel, layer or subimage it does not have (listing what it has).
ImageFile read_image(const std::filesystem::path& path, const ReadOptions& options = {});

struct WriteOptions {
  /// Stored type of every channel; the EXR default is float, integer formats default to 8 bits.
  PixelType type = PixelType::Float;
  int tile_size = 0;        ///< square tiles of this size (formats that tile); 0: scanlines
  std::string compression;  ///< e.g. "zip", "piz", "dwaa:45"; empty: the format's default
  std::string command;      ///< the command line that made the file, stamped into it
};

/// Writes `pixels` (whose bounds are the data window) with `header`'s display window, channel
/// names, colour space and metadata, through `out` (temporary, then rename).
/// Stamps Software = "Crease <version>", crease:command and the colour space.
void write_image(AtomicOutput& out, const ConstImageView& pixels, const ImageHeader& header,
                 const WriteOptions& options);

}  // namespace crease
