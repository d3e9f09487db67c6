// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "nodes/image/image.h"
#include "plugin/abi/ofx_image_effect.h"
#include "tests/ofx_host/property_store.h"

namespace crease::test::ofx_host {

/// How the test host lays an image out in memory: what real hosts vary and plug-ins get wrong.
struct ImageLayout {
  std::string depth = kOfxBitDepthFloat;
  std::string components = kOfxImageComponentRGBA;
  bool top_down = false;       ///< rows stored top row first: negative row bytes
  int row_padding = 0;         ///< bytes after each row's pixels
  bool premultiplied = false;  ///< RGB stored multiplied by A (colour clips)
  /// The host delivers this clip at `depth` whatever GetClipPreferences asked (a source it
  /// cannot convert), in strict mode too.
  bool fixed_depth = false;
};

int channel_count(const std::string& components);
std::size_t channel_bytes(const std::string& depth);

/// One image the host hands out: its memory and its property set (the handle the plug-in gets).
/// Pixels (x, y) in OpenFX pixel coordinates (y up) correspond to rows `top − 1 − y` of the
/// test's float images (nodes/image/rect.h), the plug-in's own convention
/// (plugin/support/coordinates.h).
class HostImage {
 public:
  HostImage(const OfxRectI& bounds, const ImageLayout& layout, double par, double scale);
  /// An image sharing `other`'s memory (the output clip fetched twice).
  explicit HostImage(const HostImage& other);

  OfxPropertySetHandle handle() { return props_.handle(); }
  const OfxRectI& bounds() const { return bounds_; }
  const ImageLayout& layout() const { return layout_; }

  /// Stores `rows` (float, any channel count, straight colour) where both have pixels:
  /// converted to the layout's depth and components, premultiplied when the layout says so.
  void fill_from(const ConstImageView& rows, int top);
  /// Loads `rect` (pixels) of this image into 4-channel float `rows` (Alpha → A; RGB → A = 1).
  void read_into(const ImageView& rows, int top, const OfxRectI& rect) const;
  /// Fills every sample with NaN (0 in byte and short images), so unwritten pixels show.
  void poison();

 private:
  std::byte* pixel(int x, int y) const;
  OfxRectI bounds_;
  ImageLayout layout_;
  int channels_;
  std::size_t step_;
  std::ptrdiff_t row_bytes_;
  std::shared_ptr<std::vector<std::byte>> memory_;
  std::byte* origin_ = nullptr;  ///< pixel (bounds.x1, bounds.y1)
  PropertyStore props_;
  void set_properties(double par, double scale);
};

}  // namespace crease::test::ofx_host
