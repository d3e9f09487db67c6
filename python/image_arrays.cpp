// SPDX-License-Identifier: Apache-2.0
#include "python/image_arrays.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease::python {
namespace py = pybind11;

namespace {

// Rect holds int coordinates; a side this long is far beyond any photo or texture, and keeps
// width × channels × 4 bytes, the row stride, well inside a ptrdiff_t.
constexpr py::ssize_t kMaxSide = 1 << 24;

std::string type_name(const py::handle& object) {
  return py::str(py::type::handle_of(object).attr("__name__"));
}

std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) text += fmt::format("{}{}", i ? ", " : "", a.shape(i));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

bool is_native_float32(const py::array& a) {
  const py::dtype type = a.dtype();
  return type.kind() == 'f' && type.itemsize() == 4 && type.attr("isnative").cast<bool>();
}

/// The array, checked to be float32 pixels of 2 or 3 dimensions with at least one pixel.
py::array pixel_array(const py::handle& object, const std::string& role) {
  if (!py::isinstance<py::array>(object))
    throw_bad_input(fmt::format("{}: expected a numpy array of float32 pixels, got {}", role,
                                type_name(object)));
  py::array a = py::reinterpret_borrow<py::array>(object);
  if (!is_native_float32(a))
    throw_bad_input(
        fmt::format("{}: expected float32 pixels, got {} (convert with "
                    ".astype(numpy.float32))",
                    role, std::string(py::str(a.dtype()))));
  if (a.ndim() != 2 && a.ndim() != 3)
    throw_bad_input(
        fmt::format("{}: expected shape (height, width) or (height, width, channels), "
                    "got {}",
                    role, shape_text(a)));
  if (a.shape(0) < 1 || a.shape(1) < 1)
    throw_bad_input(fmt::format("{}: the array {} holds no pixels", role, shape_text(a)));
  if (a.shape(0) > kMaxSide || a.shape(1) > kMaxSide)
    throw_bad_input(fmt::format("{}: {} is larger than an image can be (at most {} pixels a side)",
                                role, shape_text(a), kMaxSide));
  return a;
}

int channel_count(const py::array& a) {
  return a.ndim() == 3 ? int(a.shape(2)) : 1;
}

std::ptrdiff_t channel_stride(const py::array& a) {
  return a.ndim() == 3 ? std::ptrdiff_t(a.strides(2)) : std::ptrdiff_t(sizeof(float));
}

/// Whether an ImageView can describe the array's memory: each pixel's channels adjacent and
/// every address a float's (views take byte strides of any sign).
bool viewable(const py::array& a) {
  const auto address = reinterpret_cast<std::uintptr_t>(a.data());
  return (channel_count(a) == 1 || channel_stride(a) == std::ptrdiff_t(sizeof(float))) &&
         a.strides(0) % py::ssize_t(sizeof(float)) == 0 &&
         a.strides(1) % py::ssize_t(sizeof(float)) == 0 && address % alignof(float) == 0;
}

/// The bytes an array's elements span, [first, last).
std::pair<std::uintptr_t, std::uintptr_t> byte_range(const py::array& a) {
  auto first = reinterpret_cast<std::uintptr_t>(a.data()), last = first;
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    const auto reach = std::ptrdiff_t(a.shape(i) - 1) * std::ptrdiff_t(a.strides(i));
    (reach < 0 ? first : last) += std::uintptr_t(reach);  // modular: adds a negative reach
  }
  return {first, last + a.itemsize()};
}

}  // namespace

InputImage input_image(const py::handle& object, const std::string& role, int min_channels,
                       int max_channels) {
  py::array a = pixel_array(object, role);
  const int channels = channel_count(a);
  if (channels < min_channels || channels > max_channels)
    throw_bad_input(fmt::format("{}: expected {} channels, got {} (shape {})", role,
                                min_channels == max_channels
                                    ? fmt::format("{}", min_channels)
                                    : fmt::format("{} to {}", min_channels, max_channels),
                                channels, shape_text(a)));
  const Rect bounds = Rect::from_size(int(a.shape(1)), int(a.shape(0)));
  InputImage in;
  in.array = a;
  if (viewable(a)) {
    in.view = ConstImageView(static_cast<const float*>(a.data()), bounds, channels, a.strides(0),
                             a.strides(1));
    return in;
  }
  // Element by element through the byte strides, with memcpy: the addresses need not be a
  // float's.
  in.copy = Image::uninitialized(bounds, channels);
  const auto* base = static_cast<const std::byte*>(a.data());
  const std::ptrdiff_t cs = channel_stride(a);
  for (int y = 0; y < bounds.y1; ++y)
    for (int x = 0; x < bounds.x1; ++x) {
      const std::byte* pixel =
          base + std::ptrdiff_t(y) * a.strides(0) + std::ptrdiff_t(x) * a.strides(1);
      for (int c = 0; c < channels; ++c)
        std::memcpy(&in.copy.at(x, y, c), pixel + c * cs, sizeof(float));
    }
  in.view = in.copy.view();
  return in;
}

InputImage input_vector_image(const py::handle& object, const std::string& role) {
  InputImage in = input_image(object, role, 3, 4);
  if (in.view.channels() == 4) return in;
  Image map(in.view.bounds(), 4, 1.0f);
  for (int y = map.bounds().y0; y < map.bounds().y1; ++y)
    for (int x = map.bounds().x0; x < map.bounds().x1; ++x)
      std::memcpy(map.pixel(x, y), in.view.pixel(x, y), 3 * sizeof(float));
  in.copy = std::move(map);
  in.view = in.copy.view();
  return in;
}

InputImage input_mask(const py::handle& object, const std::string& role, const Rect& bounds) {
  if (object.is_none()) return {};
  InputImage in = input_image(object, role, 1, 4096);
  if (in.view.bounds() != bounds)
    throw_bad_input(fmt::format("{}: the mask is {}×{}, the maps it masks {}×{}", role,
                                in.view.bounds().width(), in.view.bounds().height(), bounds.width(),
                                bounds.height()));
  in.view = in.view.channel_range(0, 1);
  return in;
}

void require_same_size(const InputImage& a, const std::string& a_role, const InputImage& b,
                       const std::string& b_role) {
  const Rect &ra = a.view.bounds(), &rb = b.view.bounds();
  if (ra != rb)
    throw_bad_input(
        fmt::format("{} is {}×{} but {} is {}×{}: per-pixel operations pair pixels by "
                    "position",
                    a_role, ra.width(), ra.height(), b_role, rb.width(), rb.height()));
}

OutputImage::OutputImage(const py::handle& out, const Rect& bounds, int channels,
                         std::initializer_list<const InputImage*> inputs) {
  if (out.is_none()) {
    image_ = std::make_unique<Image>(bounds, channels);
    view_ = image_->view();
    return;
  }
  py::array a = pixel_array(out, "out");
  if (channel_count(a) != channels || a.shape(0) != bounds.height() || a.shape(1) != bounds.width())
    throw_bad_input(fmt::format("out: expected shape ({}, {}, {}), got {}", bounds.height(),
                                bounds.width(), channels, shape_text(a)));
  if (!a.writeable()) throw_bad_input("out: the array is read-only");
  if (!viewable(a))
    throw_bad_input(
        "out: each pixel's channels must be adjacent float32 values (a C-order array, or a crop "
        "of one)");
  const auto [first, last] = byte_range(a);
  for (const InputImage* in : inputs) {
    if (in == nullptr || !in->array || in->copied()) continue;
    const auto [in_first, in_last] = byte_range(py::reinterpret_borrow<py::array>(in->array));
    if (first < in_last && in_first < last)
      throw_bad_input("out: shares memory with an input; give a separate array");
  }
  view_ = ImageView(static_cast<float*>(a.mutable_data()), bounds, channels, a.strides(0),
                    a.strides(1));
  out_ = a;
}

py::array OutputImage::result() {
  if (out_) return py::reinterpret_borrow<py::array>(out_);
  return image_array(std::move(*image_));
}

py::array image_array(Image image) {
  auto owner = std::make_unique<Image>(std::move(image));
  const Rect bounds = owner->bounds();
  const py::ssize_t c = owner->channels(), item = sizeof(float);
  float* data = owner->data();
  py::capsule capsule(owner.get(), [](void* p) { delete static_cast<Image*>(p); });
  owner.release();  // the capsule owns it now
  return py::array(py::dtype::of<float>(),
                   {py::ssize_t(bounds.height()), py::ssize_t(bounds.width()), c},
                   {py::ssize_t(bounds.width()) * c * item, c * item, item}, data, capsule);
}

py::array channel_array(const std::shared_ptr<Image>& image, int first, int count) {
  auto owner = std::make_unique<std::shared_ptr<Image>>(image);
  const Rect bounds = image->bounds();
  const py::ssize_t c = image->channels(), item = sizeof(float);
  py::capsule capsule(owner.get(), [](void* p) { delete static_cast<std::shared_ptr<Image>*>(p); });
  owner.release();
  return py::array(py::dtype::of<float>(),
                   {py::ssize_t(bounds.height()), py::ssize_t(bounds.width()), py::ssize_t(count)},
                   {py::ssize_t(bounds.width()) * c * item, c * item, item}, image->data() + first,
                   capsule);
}

}  // namespace crease::python
