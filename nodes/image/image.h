// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <memory>

#include "nodes/image/image_view.h"

namespace crease {

/// An owning image of float pixels, tightly packed, top row first, channels interleaved.
/// Algorithms never take an Image: they take its view(), so host memory works the same way.
///
/// Pixel memory starts on a 64-byte boundary (a cache line, and any vector width); images of
/// 4 MiB or more are placed on 2 MiB boundaries and offered to the kernel for transparent huge
/// pages, which a streaming operation needs to reach memory bandwidth (with 4 KiB pages it pays a
/// TLB miss every 4 KiB, and a page fault on first touch).
class Image {
 public:
  Image() = default;
  /// Pixels covering `bounds` with `channels` channels each, every value set to `fill`.
  ///
  /// Throws a BadInput Error when the pixels would need more bytes than the machine's physical
  /// memory (no retry on this machine can succeed, so it is not the Transient OutOfMemory: a
  /// header or a setting asked for too much), and OutOfMemory when the allocation fails.
  Image(Rect bounds, int channels, float fill = 0.0f);
  /// As above, but the values are left as the allocator gives them: for a buffer that a reader
  /// fills at once, whose pages are then touched only as far as the reader gets (a truncated file
  /// claiming a large image costs what it holds, not what it claims).
  static Image uninitialized(Rect bounds, int channels);
  Image(const Image& other);
  Image& operator=(const Image& other);
  Image(Image&&) noexcept = default;
  Image& operator=(Image&&) noexcept = default;

  const Rect& bounds() const { return bounds_; }
  int channels() const { return channels_; }
  bool empty() const { return bounds_.empty(); }

  ImageView view() { return {data_.get(), bounds_, channels_}; }
  ConstImageView view() const { return {data_.get(), bounds_, channels_}; }
  operator ImageView() { return view(); }
  operator ConstImageView() const { return view(); }

  float* pixel(int x, int y) { return view().pixel(x, y); }
  const float* pixel(int x, int y) const { return view().pixel(x, y); }
  float& at(int x, int y, int c) { return pixel(x, y)[c]; }
  float at(int x, int y, int c) const { return pixel(x, y)[c]; }

  float* data() { return data_.get(); }
  const float* data() const { return data_.get(); }
  /// The number of floats: bounds().area() * channels().
  std::size_t size() const { return std::size_t(bounds_.area()) * std::size_t(channels_); }

 private:
  struct Free {
    void operator()(float* p) const;
  };
  struct NoFill {};
  Image(Rect bounds, int channels, NoFill);
  Rect bounds_;
  int channels_ = 1;
  std::unique_ptr<float[], Free> data_;
};

}  // namespace crease
