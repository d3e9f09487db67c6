// SPDX-License-Identifier: Apache-2.0
#include "tests/ofx_host/host_image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <Imath/half.h>

namespace crease::test::ofx_host {
namespace {

void store(std::byte* p, const std::string& depth, float v) {
  if (depth == kOfxBitDepthFloat) {
    std::memcpy(p, &v, 4);
  } else if (depth == kOfxBitDepthHalf) {
    const std::uint16_t b = Imath::half(v).bits();
    std::memcpy(p, &b, 2);
  } else if (depth == kOfxBitDepthShort) {
    const auto s =
        std::uint16_t(std::lround(std::clamp(std::isnan(v) ? 0.f : v, 0.f, 1.f) * 65535));
    std::memcpy(p, &s, 2);
  } else {
    *p = std::byte(std::uint8_t(std::lround(std::clamp(std::isnan(v) ? 0.f : v, 0.f, 1.f) * 255)));
  }
}

float load(const std::byte* p, const std::string& depth) {
  if (depth == kOfxBitDepthFloat) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  if (depth == kOfxBitDepthHalf) {
    std::uint16_t b;
    std::memcpy(&b, p, 2);
    Imath::half h;
    h.setBits(b);
    return float(h);
  }
  if (depth == kOfxBitDepthShort) {
    std::uint16_t s;
    std::memcpy(&s, p, 2);
    return float(s) / 65535.0f;
  }
  return float(std::uint8_t(*p)) / 255.0f;
}

}  // namespace

int channel_count(const std::string& c) {
  return c == kOfxImageComponentRGBA ? 4 : c == kOfxImageComponentRGB ? 3 : 1;
}

std::size_t channel_bytes(const std::string& d) {
  return d == kOfxBitDepthFloat ? 4 : d == kOfxBitDepthByte ? 1 : 2;
}

HostImage::HostImage(const OfxRectI& bounds, const ImageLayout& layout, double par, double scale)
    : bounds_(bounds),
      layout_(layout),
      channels_(channel_count(layout.components)),
      step_(channel_bytes(layout.depth)) {
  const int w = std::max(0, bounds.x2 - bounds.x1), h = std::max(0, bounds.y2 - bounds.y1);
  const std::ptrdiff_t row =
      std::ptrdiff_t(w) * channels_ * std::ptrdiff_t(step_) + layout.row_padding;
  memory_ = std::make_shared<std::vector<std::byte>>(std::size_t(row * std::max(h, 1)) + 16);
  std::byte* base = memory_->data();
  // Bottom-up memory: row y1 first, positive row bytes. Top-down: row y2 − 1 first, and the
  // pointer the plug-in gets (pixel (x1, y1)) is the last row in memory.
  row_bytes_ = layout.top_down ? -row : row;
  origin_ = layout.top_down ? base + row * std::max(h - 1, 0) : base;
  set_properties(par, scale);
}

HostImage::HostImage(const HostImage& other)
    : bounds_(other.bounds_),
      layout_(other.layout_),
      channels_(other.channels_),
      step_(other.step_),
      row_bytes_(other.row_bytes_),
      memory_(other.memory_),
      origin_(other.origin_) {
  set_properties(other.props_.get_double(kOfxImagePropPixelAspectRatio),
                 other.props_.get_double(kOfxImageEffectPropRenderScale));
}

void HostImage::set_properties(double par, double scale) {
  props_.set_strings(kOfxPropType, {kOfxTypeImage});
  props_.set_strings(kOfxImageEffectPropPixelDepth, {layout_.depth});
  props_.set_strings(kOfxImageEffectPropComponents, {layout_.components});
  props_.set_strings(kOfxImageEffectPropPreMultiplication,
                     {layout_.premultiplied ? kOfxImagePreMultiplied : kOfxImageUnPreMultiplied});
  props_.set_doubles(kOfxImageEffectPropRenderScale, {scale, scale});
  props_.set_doubles(kOfxImagePropPixelAspectRatio, {par});
  props_.set_pointer(kOfxImagePropData, origin_);
  props_.set_ints(kOfxImagePropBounds, {bounds_.x1, bounds_.y1, bounds_.x2, bounds_.y2});
  props_.set_ints(kOfxImagePropRegionOfDefinition,
                  {bounds_.x1, bounds_.y1, bounds_.x2, bounds_.y2});
  props_.set_ints(kOfxImagePropRowBytes, {int(row_bytes_)});
  props_.set_strings(kOfxImagePropField, {kOfxImageFieldNone});
}

std::byte* HostImage::pixel(int x, int y) const {
  return origin_ + std::ptrdiff_t(y - bounds_.y1) * row_bytes_ +
         std::ptrdiff_t(x - bounds_.x1) * channels_ * std::ptrdiff_t(step_);
}

void HostImage::fill_from(const ConstImageView& rows, int top) {
  const int n = rows.channels();
  for (int y = bounds_.y1; y < bounds_.y2; ++y)
    for (int x = bounds_.x1; x < bounds_.x2; ++x) {
      const int row = top - 1 - y;
      if (!rows.bounds().contains(x, row)) continue;
      const float* s = rows.pixel(x, row);
      float rgba[4] = {s[0], n >= 3 ? s[1] : s[0], n >= 3 ? s[2] : s[0], n == 4 ? s[3] : 1.0f};
      if (n == 1) rgba[3] = s[0];
      if (layout_.premultiplied)
        for (int c = 0; c < 3; ++c) rgba[c] *= rgba[3];
      std::byte* d = pixel(x, y);
      if (channels_ == 1) {
        store(d, layout_.depth, rgba[3]);
        continue;
      }
      for (int c = 0; c < channels_; ++c) store(d + std::size_t(c) * step_, layout_.depth, rgba[c]);
    }
}

void HostImage::read_into(const ImageView& rows, int top, const OfxRectI& r) const {
  for (int y = std::max(r.y1, bounds_.y1); y < std::min(r.y2, bounds_.y2); ++y)
    for (int x = std::max(r.x1, bounds_.x1); x < std::min(r.x2, bounds_.x2); ++x) {
      const std::byte* s = pixel(x, y);
      float* d = rows.pixel(x, top - 1 - y);
      if (channels_ == 1) {
        d[0] = d[1] = d[2] = 0;
        d[3] = load(s, layout_.depth);
        continue;
      }
      for (int c = 0; c < channels_; ++c) d[c] = load(s + std::size_t(c) * step_, layout_.depth);
      if (channels_ == 3) d[3] = 1;
    }
}

void HostImage::poison() {
  for (int y = bounds_.y1; y < bounds_.y2; ++y)
    for (int x = bounds_.x1; x < bounds_.x2; ++x)
      for (int c = 0; c < channels_; ++c)
        store(pixel(x, y) + std::size_t(c) * step_, layout_.depth,
              std::numeric_limits<float>::quiet_NaN());
}

}  // namespace crease::test::ofx_host
