// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "io/image_file.h"
#include "nodes/image/image_view.h"

namespace crease {

/// The OpenColorIO configuration Crease works in: `$OCIO` when set, else the shipped
/// ocio_config/config.ocio (found beside the installed program or in the source tree).
/// Its scene_linear role (ACEScg in the shipped config) is the working space.
class ColourConfig {
 public:
  /// The process's configuration, loaded once. Throws BadInput naming the file if it is invalid.
  static const ColourConfig& current();
  /// A configuration read from a file (tests, and hosts that choose their own).
  static std::shared_ptr<const ColourConfig> from_file(const std::filesystem::path& path);

  const std::filesystem::path& path() const { return path_; }
  /// The canonical name of a colour space, role or alias; throws BadInput listing the known names.
  std::string resolve(const std::string& name) const;
  /// True for data spaces (Raw): vectors and masks that no colour transform may touch.
  bool is_data(const std::string& name) const;
  std::string working_space() const { return resolve("scene_linear"); }
  std::string data_space() const { return resolve("data"); }
  /// Luminance weights of the working space (the config's `luma`), for photos made grey.
  std::array<float, 3> luma() const;
  std::vector<std::string> colour_spaces() const;
  std::vector<std::string> displays() const;
  std::vector<std::string> views(const std::string& display) const;
  /// The colour space a display/view transform produces: the view's display colour space
  /// ("sRGB - Display"), or its colour space for views without a view transform ("Raw").
  /// Throws BadInput, listing what the config has, for an unknown display or view.
  std::string display_colourspace(const std::string& display, const std::string& view) const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  ColourConfig(std::filesystem::path path, std::shared_ptr<const Impl> impl)
      : path_(std::move(path)), impl_(std::move(impl)) {}
  std::filesystem::path path_;
  std::shared_ptr<const Impl> impl_;
};

/// The colour space an input is taken to be in, in this order: the user's `override` (from
/// --colorspace/--from); the data space when no channel is colour (N.x, Z, mask: only R, G, B,
/// A and Y, bare or as a layer's last part, are colour); the space the file declares; else the
/// working space for float files and sRGB texture for 8- and 16-bit ones (photos).
/// Returns the canonical name. Throws a bad-input error naming `file` (the header's) when the
/// declaration is not a colour space of `config`, and one naming the space when `override` is not.
std::string input_colourspace(const ColourConfig& config, const ImageHeader& header,
                              const std::string& file, const std::string& override = {});

struct ColourTransformOptions {
  std::string from;  ///< source colour space (any name the config resolves)
  std::string to;    ///< destination colour space; or, with `view`, the display
  std::string view;  ///< non-empty: a display/view transform to display `to`
  /// The channel holding alpha, or -1. Colour is unpremultiplied before a transform and
  /// premultiplied after, so edges stay right through non-linear curves.
  int alpha_channel = -1;
};

/// dst = OCIO transform of src over `region`. The first three channels are colour; one- and
/// two-channel images are grey (transformed as equal R, G, B); other channels are copied.
/// A transform to or from a data space is a copy. dst may be src.
void convert_colour(const ColourConfig& config, const ImageView& dst, const ConstImageView& src,
                    const Rect& region, const ColourTransformOptions& options);

}  // namespace crease
