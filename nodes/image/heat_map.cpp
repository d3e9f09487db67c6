// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/heat_map.h"

#include <algorithm>
#include <cmath>

#include "nodes/error.h"
#include "nodes/image/bitmap_text.h"

namespace crease {
namespace {

// The magma colour map (van der Walt and Smith's perceptually uniform maps for matplotlib) at
// t = 0, 1/8, …, 1, sRGB-encoded.
constexpr std::array<std::array<float, 3>, 9> kMagma{{{0x00, 0x00, 0x04},
                                                      {0x1c, 0x10, 0x44},
                                                      {0x4f, 0x12, 0x7b},
                                                      {0x81, 0x25, 0x81},
                                                      {0xb5, 0x36, 0x7a},
                                                      {0xe5, 0x50, 0x64},
                                                      {0xfb, 0x87, 0x61},
                                                      {0xfe, 0xc2, 0x87},
                                                      {0xfc, 0xfd, 0xbf}}};

}  // namespace

std::array<float, 3> heat_colour(float t) {
  // NaN is clamped to 0 too: an undefined error shows as none rather than as a stray colour.
  t = t > 0 ? std::min(t, 1.0f) : 0.0f;
  const float at = t * float(kMagma.size() - 1);
  const int i = std::min(int(at), int(kMagma.size()) - 2);
  const float f = at - float(i);
  std::array<float, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[std::size_t(k)] = ((1 - f) * kMagma[std::size_t(i)][std::size_t(k)] +
                         f * kMagma[std::size_t(i) + 1][std::size_t(k)]) /
                        255.0f;
  return c;
}

void heat_map(const ImageView& dst, const ConstImageView& values, const Rect& region) {
  if (dst.channels() < 3) throw_processing("heat_map: the destination needs three channels");
  require_covers(dst, region, "heat_map", "destination");
  require_covers(values, region, "heat_map", "values");
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) {
      const std::array<float, 3> c = heat_colour(values.pixel(x, y)[0]);
      float* out = dst.pixel(x, y);
      out[0] = c[0], out[1] = c[1], out[2] = c[2];
    }
}

Image heat_map_with_scale(const ConstImageView& values, const std::string& caption) {
  const Rect& b = values.bounds();
  const int s = std::clamp(b.width() / 256, 1, 8);
  Image out(Rect{b.x0, b.y0, b.x1, b.y1 + 21 * s}, 3);  // the strip is black where not drawn
  heat_map(out, values, b);
  const Rect ramp{b.x0, b.y1 + 2 * s, b.x1, b.y1 + 8 * s};
  for (int y = ramp.y0; y < ramp.y1; ++y)
    for (int x = ramp.x0; x < ramp.x1; ++x) {
      const float t = b.width() > 1 ? float(x - b.x0) / float(b.width() - 1) : 0.0f;
      const std::array<float, 3> c = heat_colour(t);
      std::copy(c.begin(), c.end(), out.pixel(x, y));
    }
  TextStyle style;
  style.scale = s;
  const int text_y = b.y1 + 10 * s;
  const Rect all = out.bounds();
  draw_text(out, all, b.x0, text_y, "0", style);
  draw_text(out, all, b.x1 - text_width("1", s), text_y, "1", style);
  const std::string fitted = fit_text(caption, b.width() - 2 * text_width("00", s), s);
  draw_text(out, all, b.x0 + (b.width() - text_width(fitted, s)) / 2, text_y, fitted, style);
  return out;
}

}  // namespace crease
