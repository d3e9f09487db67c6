// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <type_traits>

#include "nodes/error.h"
#include "nodes/image/rect.h"

namespace crease {

/// A non-owning view of float pixels: the form in which every algorithm in nodes/ sees an image,
/// whether the memory belongs to an OpenFX host, an EXR just read by the CLI or an owning Image.
///
/// - `origin` points at channel 0 of pixel (bounds.x0, bounds.y0), the top-left pixel (y runs down,
///   see Rect). Bounds need not start at (0, 0).
/// - `row_stride` is the signed distance in bytes from a pixel to the one below it; negative when
///   memory holds rows bottom-up (an OpenFX image seen in y-down order).
/// - `pixel_stride` is the distance in bytes from a pixel to the one on its right; it may exceed
///   `channels * sizeof(float)`, so the RGB of an RGBA buffer is a 3-channel view.
///
/// `T` is `float` for a writable view and `const float` for a read-only one; a writable view
/// converts to a read-only one.
template <class T>
class BasicImageView {
  static_assert(std::is_same_v<std::remove_const_t<T>, float>, "pixels are float");
  using Byte = std::conditional_t<std::is_const_v<T>, const std::byte, std::byte>;

 public:
  BasicImageView() = default;
  BasicImageView(T* origin, Rect bounds, int channels, std::ptrdiff_t row_stride,
                 std::ptrdiff_t pixel_stride)
      : origin_(origin),
        bounds_(bounds),
        channels_(channels),
        row_stride_(row_stride),
        pixel_stride_(pixel_stride) {
    if (channels < 1 || (origin == nullptr && !bounds.empty()))
      throw_processing("image view: needs at least one channel and pixel memory");
  }
  /// A view of tightly packed pixels: rows of `bounds.width() * channels` floats, top row first.
  BasicImageView(T* origin, Rect bounds, int channels)
      : BasicImageView(origin, bounds, channels,
                       std::ptrdiff_t(bounds.width()) * channels * std::ptrdiff_t(sizeof(float)),
                       std::ptrdiff_t(channels) * std::ptrdiff_t(sizeof(float))) {}

  operator BasicImageView<const float>() const {
    return {origin_, bounds_, channels_, row_stride_, pixel_stride_};
  }

  const Rect& bounds() const { return bounds_; }
  int channels() const { return channels_; }
  std::ptrdiff_t row_stride() const { return row_stride_; }
  std::ptrdiff_t pixel_stride() const { return pixel_stride_; }
  bool empty() const { return bounds_.empty(); }

  /// Channel 0 of pixel (x, y); (x, y) must lie inside bounds().
  T* pixel(int x, int y) const {
    auto* base = reinterpret_cast<Byte*>(origin_);
    return reinterpret_cast<T*>(base + std::ptrdiff_t(y - bounds_.y0) * row_stride_ +
                                std::ptrdiff_t(x - bounds_.x0) * pixel_stride_);
  }
  /// The contiguous run of `count` channels starting at `first`, as a view of the same pixels.
  BasicImageView channel_range(int first, int count) const {
    if (first < 0 || count < 1 || first + count > channels_)
      throw_processing("image view: channel range outside the image's channels");
    return {pixel(bounds_.x0, bounds_.y0) + first, bounds_, count, row_stride_, pixel_stride_};
  }
  /// The part of this view inside `r`, sharing its memory.
  BasicImageView cropped(const Rect& r) const {
    Rect b = intersect(bounds_, r);
    return {b.empty() ? origin_ : pixel(b.x0, b.y0), b, channels_, row_stride_, pixel_stride_};
  }

 private:
  T* origin_ = nullptr;
  Rect bounds_;
  int channels_ = 1;
  std::ptrdiff_t row_stride_ = 0;
  std::ptrdiff_t pixel_stride_ = 0;
};

using ImageView = BasicImageView<float>;
using ConstImageView = BasicImageView<const float>;

/// Throws unless `view` covers `region`: the check every image operation makes of its arguments.
void require_covers(const ConstImageView& view, const Rect& region, const char* operation,
                    const char* role);

}  // namespace crease
