// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/clip.h"

#include <cstdlib>
#include <utility>

#include <fmt/format.h>

#include "nodes/error.h"
#include "plugin/support/host.h"
#include "plugin/support/status.h"

namespace crease::ofx {
namespace {

Depth depth_of(const std::string& clip, const std::string& depth) {
  if (depth == kOfxBitDepthFloat) return Depth::Float;
  if (depth == kOfxBitDepthHalf) return Depth::Half;
  if (depth == kOfxBitDepthShort) return Depth::Short;
  if (depth == kOfxBitDepthByte) return Depth::Byte;
  throw_bad_input(fmt::format("{}: pixel depth '{}' is not supported (byte, short, half or float)",
                              clip, depth));
}

Components components_of(const std::string& clip, const std::string& components) {
  if (components == kOfxImageComponentRGBA) return Components::RGBA;
  if (components == kOfxImageComponentRGB) return Components::RGB;
  if (components == kOfxImageComponentAlpha) return Components::Alpha;
  throw_bad_input(
      fmt::format("{}: components '{}' are not supported (RGBA, RGB or Alpha)", clip, components));
}

Premultiplication premultiplication_of(const std::string& value) {
  if (value == kOfxImagePreMultiplied) return Premultiplication::Premultiplied;
  if (value == kOfxImageOpaque) return Premultiplication::Opaque;
  return Premultiplication::Unpremultiplied;
}

}  // namespace

Clip::Clip(OfxImageEffectHandle effect, const char* name) : name_(name) {
  OfxPropertySetHandle props = nullptr;
  check(suites().effect->clipGetHandle(effect, name, &handle_, &props), "clipGetHandle", name);
  if (!handle_) throw HostError(kOfxStatErrBadHandle, fmt::format("clip {}: null handle", name));
  props_ = PropertySet(props);
}

bool Clip::connected() const {
  return props_.get_int_or(kOfxImageClipPropConnected, 1) != 0;
}

OfxRectD Clip::region_of_definition(OfxTime time) const {
  OfxRectD r{};
  check(suites().effect->clipGetRegionOfDefinition(handle_, time, &r), "clipGetRegionOfDefinition",
        name_);
  return r;
}

ClipImage::ClipImage(const Clip& clip, OfxTime time, const OfxRectD* region)
    : clip_name_(clip.name()), suite_(suites().effect) {
  OfxPropertySetHandle image = nullptr;
  const OfxStatus status = suite_->clipGetImage(clip.handle(), time, region, &image);
  if (status == kOfxStatFailed || (status == kOfxStatOK && !image)) return;  // no image there
  check(status, "clipGetImage", clip_name_);
  handle_ = image;
  try {
    read_properties();
  } catch (...) {
    suite_->clipReleaseImage(handle_);  // a constructor that throws runs no destructor
    handle_ = nullptr;
    throw;
  }
}

void ClipImage::read_properties() {
  const PropertySet p(handle_);
  depth_ = depth_of(clip_name_, p.get_string(kOfxImageEffectPropPixelDepth));
  components_ = components_of(clip_name_, p.get_string(kOfxImageEffectPropComponents));
  premultiplication_ =
      premultiplication_of(p.get_string_or(kOfxImageEffectPropPreMultiplication, ""));
  par_ = p.get_double_or(kOfxImagePropPixelAspectRatio, 1.0);
  bounds_ = {p.get_int(kOfxImagePropBounds, 0), p.get_int(kOfxImagePropBounds, 1),
             p.get_int(kOfxImagePropBounds, 2), p.get_int(kOfxImagePropBounds, 3)};
  row_bytes_ = p.get_int(kOfxImagePropRowBytes);
  data_ = p.get_pointer(kOfxImagePropData);
  const bool has_pixels = bounds_.x2 > bounds_.x1 && bounds_.y2 > bounds_.y1;
  const std::ptrdiff_t min_row =
      std::ptrdiff_t(bounds_.x2 - bounds_.x1) * channels() * std::ptrdiff_t(bytes_per_channel());
  if (has_pixels && (!data_ || std::abs(row_bytes_) < min_row))
    throw HostError(kOfxStatErrBadHandle,
                    fmt::format("{}: the host's image has no pixel data or rows of {} bytes for "
                                "{} pixels",
                                clip_name_, row_bytes_, bounds_.x2 - bounds_.x1));
}

ClipImage::ClipImage(ClipImage&& other) noexcept
    : clip_name_(std::move(other.clip_name_)),
      suite_(other.suite_),
      handle_(std::exchange(other.handle_, nullptr)),
      bounds_(other.bounds_),
      row_bytes_(other.row_bytes_),
      data_(other.data_),
      depth_(other.depth_),
      components_(other.components_),
      premultiplication_(other.premultiplication_),
      par_(other.par_) {}

ClipImage::~ClipImage() {
  if (handle_) suite_->clipReleaseImage(handle_);  // nothing to do if it fails
}

int ClipImage::channels() const {
  return components_ == Components::RGBA ? 4 : components_ == Components::RGB ? 3 : 1;
}

std::size_t ClipImage::bytes_per_channel() const {
  return depth_ == Depth::Float ? 4 : depth_ == Depth::Byte ? 1 : 2;
}

std::byte* ClipImage::pixel(int x, int y) const {
  return static_cast<std::byte*>(data_) + std::ptrdiff_t(y - bounds_.y1) * row_bytes_ +
         std::ptrdiff_t(x - bounds_.x1) * channels() * std::ptrdiff_t(bytes_per_channel());
}

}  // namespace crease::ofx
