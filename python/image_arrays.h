// SPDX-License-Identifier: Apache-2.0
#pragma once

// numpy arrays as Crease images, and Crease images as numpy arrays.
//
// An image array is float32 with shape (H, W, C), channels interleaved; (H, W) is read as one
// channel. Row 0 is the image's top row, as image files store rows and as Crease's Rect runs
// (y down): pixel (x, y) of an image whose data window starts at (x0, y0) is
// array[y − y0, x − x0]. An array carries no origin, so an image made from one starts at (0, 0).

#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "nodes/image/image.h"

namespace crease::python {

/// An array seen as an image for the length of a call. The view points into the array's own
/// memory whenever its layout allows (float32, each pixel's channels adjacent, 4-byte aligned
/// strides of any sign: C order, a crop, a vertical flip, every other column); otherwise (the
/// channels themselves strided, as in a[..., ::2], or a three-channel map that needs its A) it
/// points into a copy. Either way the results are the same.
struct InputImage {
  ConstImageView view;
  Image copy;              ///< the pixels, when the array could not be viewed in place
  pybind11::object array;  ///< keeps the array's memory alive while the GIL is released
  bool copied() const { return !copy.empty(); }
};

/// `array` as an image of `min_channels` to `max_channels` channels. Throws BadInput naming
/// `role` for anything but a numpy array of float32 with 2 or 3 dimensions and at least one
/// pixel (a float64 array is refused rather than rounded: say .astype(numpy.float32)).
InputImage input_image(const pybind11::handle& array, const std::string& role, int min_channels,
                       int max_channels);

/// A normal or difference map: three channels (xyz; A = 1 is added, as read_vector_image does
/// for a file holding xyz alone) or four (xyz, validity).
InputImage input_vector_image(const pybind11::handle& array, const std::string& role);

/// An optional mask: None (no mask) or an image whose first channel is the mask; its size must
/// be `bounds`'s.
InputImage input_mask(const pybind11::handle& array, const std::string& role, const Rect& bounds);

/// Throws BadInput naming both roles unless `b` has the size of `a` (per-pixel operations pair
/// pixels by position, as require_same_window does for files).
void require_same_size(const InputImage& a, const std::string& a_role, const InputImage& b,
                       const std::string& b_role);

/// Where a call writes its result: the caller's `out` array (checked: float32, writable, shape
/// (H, W, channels) of `bounds`, channels adjacent, sharing no memory with `inputs`) viewed in
/// place, or a new image handed to Python without a copy.
class OutputImage {
 public:
  OutputImage(const pybind11::handle& out, const Rect& bounds, int channels,
              std::initializer_list<const InputImage*> inputs);
  const ImageView& view() const { return view_; }
  /// `out` itself, or an array owning the new image. Call with the GIL held.
  pybind11::array result();

 private:
  ImageView view_;
  std::unique_ptr<Image> image_;
  pybind11::object out_;
};

/// `image` as an array (H, W, C) that owns it: the array's buffer is the image's memory.
pybind11::array image_array(Image image);

/// Channels [first, first + count) of `image` as an array (H, W, count) viewing its memory: the
/// arrays of one render's AOVs share one image, which lives as long as any of them.
pybind11::array channel_array(const std::shared_ptr<Image>& image, int first, int count);

}  // namespace crease::python
