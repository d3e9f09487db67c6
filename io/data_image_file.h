// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "io/image_file.h"

namespace crease {

/// Normal maps, difference maps and masks as files: images that hold data, not colour, so no
/// colour transform ever touches them (docs/conventions.md, "Vector images"). Normal and difference
/// maps are float EXR, RGB = signed xyz (camera space: x right, y up, z toward the camera),
/// A = validity.

/// The channels a normal or difference map is read from: `channels` when given (names or layers,
/// as ReadOptions::channels), else R,G,B (and A when present), else the channels of a file that
/// has exactly 3. Throws BadInput naming the file when none of these applies.
std::string vector_channels(const ImageHeader& header, const std::string& channels,
                            const std::filesystem::path& path);

/// Reads a normal or difference map as 4 channels, RGB = xyz and A = validity (1 when the file
/// has only xyz). `channels` as vector_channels(). Throws BadInput naming the file.
ImageFile read_vector_image(const std::filesystem::path& path, const std::string& channels = {});

/// Reads a mask: the file's first channel (a grey file's only one, an RGB(A) file's R), as stored
/// (8- and 16-bit files scale to 0..1; no colour transform). Throws BadInput naming both files
/// unless its data window covers `window` (the data window of `for_file`, the map it masks).
Image read_mask_image(const std::filesystem::path& path, const Rect& window,
                      const std::filesystem::path& for_file);

/// "64x48 at (10, 20)": a data window as messages give it.
std::string window_text(const Rect& window);

/// Throws BadInput naming both files unless the two maps have the same data window: per-pixel
/// operations pair pixels by position, so maps of different sizes are an input error.
void require_same_window(const ImageFile& a, const std::filesystem::path& a_path,
                         const ImageFile& b, const std::filesystem::path& b_path);

/// Throws BadInput unless `output` names an EXR file (.exr, any case): the only format that
/// holds signed float vectors with a data window. `what` names what the command writes, for the
/// message ("normal maps"). Call it before the work.
void require_exr_output(const std::filesystem::path& output, std::string_view what);

/// Writes a normal or difference map (4 channels: RGB, A) as float EXR through `out`, with the
/// display window and metadata of `like` (the input it was computed from), channels R,G,B,A,
/// the data colour space and `command` stamped in; commits it.
void write_vector_image(AtomicOutput& out, const ConstImageView& pixels, const ImageHeader& like,
                        const std::string& command);

}  // namespace crease
