// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image.h"
#include "nodes/image/image_view.h"
#include "plugin/support/clip.h"

namespace crease::ofx {

/// How a node reads one input.
struct InputOptions {
  /// Colour (a photo): a premultiplied image is unpremultiplied (RGB / A where A > 0) so the
  /// node sees the colour itself. Vector and mask inputs leave this false: their RGB is data,
  /// never multiplied by A.
  bool colour = false;
  /// For byte and short images, a pixel whose colour channel is at the top code has lost its
  /// intensity: its colour channels become NaN, which every node skips (as the CLI treats 8- and
  /// 16-bit photo files, method/working_photo.h).
  bool clip_top_code = false;
};

/// A clip image as the nodes see it: float pixels, rows running down from `top`
/// (plugin/support/coordinates.h), the channels the host delivered (RGBA 4, RGB 3, Alpha 1). A
/// float image with nothing to undo is viewed in the host's memory, the view's row stride the
/// negated row bytes (host rows run up); other depths, and colour to unpremultiply, are converted
/// into a copy. Empty for an empty ClipImage.
class InputPixels {
 public:
  InputPixels() = default;
  InputPixels(const ClipImage& image, int top, const InputOptions& options = {});

  const ConstImageView& view() const { return view_; }
  bool empty() const { return view_.empty(); }
  /// A one-channel view of the mask the image holds: its alpha (RGBA, Alpha) or red (RGB).
  ConstImageView mask_channel() const;

 private:
  Image copy_;
  ConstImageView view_;
};

/// The render window of the output image as a 4-channel float view (RGBA), rows running down
/// from `top`, zero-filled: a float RGBA output is written in place; any other depth or
/// components through a buffer that commit() converts into the host's image. Throws HostError
/// when the host's image does not cover the window.
class OutputPixels {
 public:
  OutputPixels(const ClipImage& image, const Rect& window, int top);

  const ImageView& view() const { return view_; }
  /// Converts a buffered result into the host's image; nothing to do for in-place output.
  void commit() const;

 private:
  const ClipImage& image_;
  int top_;
  Image buffer_;
  ImageView view_;
};

}  // namespace crease::ofx
