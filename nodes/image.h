// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

#include "nodes/image_view.h"

namespace crease {

/// An owning image of float pixels, tightly packed, top row first, channels interleaved.
/// Algorithms never take an Image: they take its view(), so host memory works the same way.
class Image {
 public:
  Image() = default;
  /// Pixels covering `bounds` with `channels` channels each, every value set to `fill`.
  Image(Rect bounds, int channels, float fill = 0.0f);

  const Rect& bounds() const { return bounds_; }
  int channels() const { return channels_; }
  bool empty() const { return bounds_.empty(); }

  ImageView view() { return {data_.data(), bounds_, channels_}; }
  ConstImageView view() const { return {data_.data(), bounds_, channels_}; }
  operator ImageView() { return view(); }
  operator ConstImageView() const { return view(); }

  float* pixel(int x, int y) { return view().pixel(x, y); }
  const float* pixel(int x, int y) const { return view().pixel(x, y); }
  float& at(int x, int y, int c) { return pixel(x, y)[c]; }
  float at(int x, int y, int c) const { return pixel(x, y)[c]; }

  float* data() { return data_.data(); }
  const float* data() const { return data_.data(); }

 private:
  Rect bounds_;
  int channels_ = 1;
  std::vector<float> data_;
};

}  // namespace crease
