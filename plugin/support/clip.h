// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>

#include "plugin/abi/ofx_image_effect.h"
#include "plugin/support/properties.h"

namespace crease::ofx {

enum class Depth { Byte, Short, Half, Float };
enum class Components { RGBA, RGB, Alpha };
enum class Premultiplication { Opaque, Premultiplied, Unpremultiplied };

/// One of an instance's clips (clipGetHandle), by name.
class Clip {
 public:
  Clip(OfxImageEffectHandle effect, const char* name);

  const std::string& name() const { return name_; }
  OfxImageClipHandle handle() const { return handle_; }
  const PropertySet& properties() const { return props_; }
  bool connected() const;
  /// Canonical coordinates; throws HostError when the host cannot say (an unconnected clip).
  OfxRectD region_of_definition(OfxTime time) const;

 private:
  std::string name_;
  OfxImageClipHandle handle_ = nullptr;
  PropertySet props_;
};

/// An image fetched from a clip (clipGetImage), released when this is destroyed. What the host
/// delivered is read from the image's own properties, never assumed from what was asked for:
/// bounds (pixels, y up, not necessarily at 0), signed row bytes, depth, components,
/// premultiplication and pixel aspect ratio.
class ClipImage {
 public:
  /// The image of `clip` at `time`, over `region` (canonical; null: all of it). Empty when the
  /// host has none (an unconnected optional input, a frame it lacks). Throws BadInput naming the
  /// clip for a depth or components the nodes cannot read.
  ClipImage(const Clip& clip, OfxTime time, const OfxRectD* region);
  ~ClipImage();
  ClipImage(const ClipImage&) = delete;
  ClipImage& operator=(const ClipImage&) = delete;
  ClipImage(ClipImage&& other) noexcept;
  ClipImage& operator=(ClipImage&&) = delete;

  bool empty() const { return handle_ == nullptr; }
  const std::string& clip_name() const { return clip_name_; }
  OfxRectI bounds() const { return bounds_; }
  std::ptrdiff_t row_bytes() const { return row_bytes_; }
  void* data() const { return data_; }
  Depth depth() const { return depth_; }
  Components components() const { return components_; }
  Premultiplication premultiplication() const { return premultiplication_; }
  double pixel_aspect_ratio() const { return par_; }
  int channels() const;
  std::size_t bytes_per_channel() const;
  /// The address of pixel (x, y), pixel coordinates inside bounds().
  std::byte* pixel(int x, int y) const;

 private:
  void read_properties();
  std::string clip_name_;
  const OfxImageEffectSuiteV1* suite_ = nullptr;
  OfxPropertySetHandle handle_ = nullptr;
  OfxRectI bounds_{};
  std::ptrdiff_t row_bytes_ = 0;
  void* data_ = nullptr;
  Depth depth_ = Depth::Float;
  Components components_ = Components::RGBA;
  Premultiplication premultiplication_ = Premultiplication::Unpremultiplied;
  double par_ = 1;
};

}  // namespace crease::ofx
