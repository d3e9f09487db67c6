// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <optional>
#include <string>

#include "io/image_file.h"
#include "nodes/image/image.h"

namespace crease {

/// How a request's photos are read (read_working_photo's settings) and where their subject is.
struct PhotoReading {
  std::string colorspace, channels;  ///< read_working_photo's
  std::optional<float> saturation;
  std::string mask;  ///< the subject (channel 0 > 0.5), covering the photos; optional
};

/// Reads a photo and brings its colour (first three channels, or its grey) to the working space,
/// from its colour space (declared, or `colorspace`; see input_colourspace). A pixel is clipped
/// (mark_clipped) where an 8/16-bit file stores any colour channel at its top code, or where a
/// working-space colour channel reaches `saturation`. Maps that are not photos (albedo) pass
/// `clip` false: their top code is a real value.
ImageFile read_working_photo(const std::string& path, const std::string& colorspace,
                             const std::string& channels, std::optional<float> saturation,
                             bool clip = true);

/// A photo's subject mask (channel 0 > 0.5 is the subject), which is data: read as stored, no
/// colour transform. Throws BadInput naming both files unless it covers `need` (the photo's
/// pixels) and selects at least one of them.
Image read_photo_mask(const std::string& path, const Rect& need, const std::string& photo_path);

/// Marks the pixels of a working-space photo whose intensity is unknown: every colour channel
/// (the first three, or fewer) becomes NaN, which every node skips, where `top_code` (optional,
/// channel 0 > 0) marks a stored value at the file's or host's top code, or where a colour channel
/// reaches `saturation` (when given). Over the photo's bounds; `top_code` must cover them.
void mark_clipped(const ImageView& photo, const ConstImageView& top_code,
                  std::optional<float> saturation);

/// The working-space luminance of a working-space colour image over its bounds (the config's
/// luma weights, ColourConfig::luma()); a one- or two-channel image is grey already and copied.
Image working_luminance(const ConstImageView& colour);

/// The shading a refinement's one-albedo model sees: `luminance` over `albedo` (channel 0;
/// empty: the luminance itself), over the luminance's bounds (nodes/image/channel_arithmetic.h).
Image shading_of(const Image& luminance, const ConstImageView& albedo);

/// An RGB colour given as `file`, whose header is `header`, stores it (0..1 for 8- and 16-bit
/// files: what a colour picker shows), in the working space, converted as read_working_photo
/// converts the file's pixels.
std::array<float, 3> working_colour(const ImageHeader& header, const std::string& file,
                                    const std::string& colorspace,
                                    const std::array<float, 3>& stored);

}  // namespace crease
