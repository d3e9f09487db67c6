// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/pixel_views.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <Imath/half.h>
#include <fmt/format.h>

#include "plugin/support/coordinates.h"
#include "plugin/support/status.h"

namespace crease::ofx {
namespace {

float load(const std::byte* p, Depth depth) {
  switch (depth) {
    case Depth::Float: {
      float v;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
    case Depth::Half: {
      Imath::half h;
      std::uint16_t bits;
      std::memcpy(&bits, p, sizeof bits);
      h.setBits(bits);
      return float(h);
    }
    case Depth::Short: {
      std::uint16_t v;
      std::memcpy(&v, p, sizeof v);
      return float(v) / 65535.0f;
    }
    case Depth::Byte:
      return float(std::uint8_t(*p)) / 255.0f;
  }
  return 0;
}

void store(std::byte* p, Depth depth, float v) {
  switch (depth) {
    case Depth::Float:
      std::memcpy(p, &v, sizeof v);
      return;
    case Depth::Half: {
      const std::uint16_t bits = Imath::half(v).bits();
      std::memcpy(p, &bits, sizeof bits);
      return;
    }
    case Depth::Short: {
      // NaN (an invalid sample) and negative values store as 0, values above 1 as white.
      const float c = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
      const auto s = std::uint16_t(std::lround(c * 65535.0f));
      std::memcpy(p, &s, sizeof s);
      return;
    }
    case Depth::Byte: {
      const float c = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
      *p = std::byte(std::uint8_t(std::lround(c * 255.0f)));
      return;
    }
  }
}

}  // namespace

InputPixels::InputPixels(const ClipImage& image, int top, const InputOptions& options) {
  if (image.empty()) return;
  const OfxRectI b = image.bounds();
  const Rect rows = to_rows(b, top);
  const int channels = image.channels();
  if (rows.empty()) return;
  const bool integer = image.depth() == Depth::Byte || image.depth() == Depth::Short;
  const bool unpremultiply = options.colour && channels == 4 &&
                             image.premultiplication() == Premultiplication::Premultiplied;
  const bool clip = options.clip_top_code && integer;
  if (image.depth() == Depth::Float && !unpremultiply) {
    // Node row top − y2 is host row y2 − 1, the top one; going down a row is −row bytes.
    view_ = ConstImageView(reinterpret_cast<const float*>(image.pixel(b.x1, b.y2 - 1)), rows,
                           channels, -image.row_bytes(),
                           std::ptrdiff_t(channels) * std::ptrdiff_t(sizeof(float)));
    return;
  }
  copy_ = Image(rows, channels);
  const std::size_t step = image.bytes_per_channel();
  const int colour = std::min(channels, 3);
  for (int y = b.y1; y < b.y2; ++y)
    for (int x = b.x1; x < b.x2; ++x) {
      const std::byte* src = image.pixel(x, y);
      float* dst = copy_.pixel(x, top - 1 - y);
      bool top_code = false;
      for (int c = 0; c < channels; ++c) {
        dst[c] = load(src + std::size_t(c) * step, image.depth());
        if (c < colour && channels > 1) top_code = top_code || dst[c] >= 1.0f;
      }
      if (unpremultiply && dst[3] > 0)
        for (int c = 0; c < 3; ++c) dst[c] /= dst[3];
      if (clip && top_code)
        for (int c = 0; c < colour; ++c) dst[c] = std::numeric_limits<float>::quiet_NaN();
    }
  view_ = copy_.view();
}

ConstImageView InputPixels::mask_channel() const {
  if (view_.empty() || view_.channels() == 1) return view_;
  return view_.channel_range(view_.channels() == 4 ? 3 : 0, 1);
}

OutputPixels::OutputPixels(const ClipImage& image, const Rect& window, int top)
    : image_(image), top_(top) {
  if (image.empty())
    throw HostError(kOfxStatFailed, "the host gave no output image to render into");
  const Rect rows = to_rows(image.bounds(), top);
  if (!rows.contains(window))
    throw HostError(
        kOfxStatErrValue,
        fmt::format("the host's output image [{},{})x[{},{}) does not cover the "
                    "render window",
                    image.bounds().x1, image.bounds().x2, image.bounds().y1, image.bounds().y2));
  if (image.depth() == Depth::Float && image.components() == Components::RGBA) {
    const OfxRectI b = image.bounds();
    const ImageView whole(reinterpret_cast<float*>(image.pixel(b.x1, b.y2 - 1)), rows, 4,
                          -image.row_bytes(), 4 * std::ptrdiff_t(sizeof(float)));
    view_ = whole.cropped(window);
    for (int y = window.y0; y < window.y1; ++y)
      std::fill_n(view_.pixel(window.x0, y), 4 * window.width(), 0.0f);
    return;
  }
  buffer_ = Image(window, 4, 0.0f);
  view_ = buffer_.view();
}

void OutputPixels::commit() const {
  if (buffer_.empty()) return;
  const Rect w = buffer_.bounds();
  const std::size_t step = image_.bytes_per_channel();
  const int channels = image_.channels();
  for (int row = w.y0; row < w.y1; ++row)
    for (int x = w.x0; x < w.x1; ++x) {
      const float* src = buffer_.pixel(x, row);
      std::byte* dst = image_.pixel(x, top_ - 1 - row);
      if (channels == 1) {
        store(dst, image_.depth(), src[3]);
        continue;
      }
      for (int c = 0; c < channels; ++c) store(dst + std::size_t(c) * step, image_.depth(), src[c]);
    }
}

}  // namespace crease::ofx
