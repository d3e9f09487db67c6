// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/normal_encoding.h"

#include <cmath>

#include "nodes/image/parallel.h"

namespace crease {
namespace {

void require_permutation(const NormalEncoding& e, const char* operation) {
  const auto& c = e.channel;
  for (int k : c)
    if (k < 0 || k > 2) throw_processing(std::string(operation) + ": channels must be 0, 1 or 2");
  if (c[0] == c[1] || c[0] == c[2] || c[1] == c[2])
    throw_processing(std::string(operation) + ": each axis needs its own channel");
}

}  // namespace

bool NormalEncoding::is_native() const {
  return channel == std::array<int, 3>{0, 1, 2} && sign == std::array<float, 3>{1, 1, 1} && !packed;
}

void decode_normals(const ImageView& dst, const ConstImageView& src, const Rect& region,
                    const NormalEncoding& encoding) {
  require_covers(dst, region, "decode_normals", "destination");
  require_covers(src, region, "decode_normals", "source");
  require_permutation(encoding, "decode_normals");
  if (dst.channels() < 4 || src.channels() < 3)
    throw_processing("decode_normals: needs an RGB or RGBA source and an RGBA destination");
  const auto& channel = encoding.channel;
  const auto& sign = encoding.sign;
  const bool packed = encoding.packed;
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float* s = src.pixel(x, y);
        float* d = dst.pixel(x, y);
        for (std::size_t axis = 0; axis < 3; ++axis) {
          const float v = s[channel[axis]];
          d[axis] = sign[axis] * (packed ? 2 * v - 1 : v);
        }
        if (packed) {
          const float length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          if (length > 0)
            for (int k = 0; k < 3; ++k) d[k] /= length;
        }
        d[3] = src.channels() > 3 ? s[3] : 1.0f;
      }
  });
}

void encode_normals(const ImageView& normals, const Rect& region, const NormalEncoding& encoding) {
  require_covers(normals, region, "encode_normals", "normals");
  require_permutation(encoding, "encode_normals");
  if (normals.channels() < 3) throw_processing("encode_normals: needs RGB normals");
  const auto& channel = encoding.channel;
  const auto& sign = encoding.sign;
  const bool packed = encoding.packed;
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        float* p = normals.pixel(x, y);
        float stored[3];
        for (std::size_t axis = 0; axis < 3; ++axis) {
          const float v = sign[axis] * p[axis];
          stored[channel[axis]] = packed ? v * 0.5f + 0.5f : v;
        }
        for (int k = 0; k < 3; ++k) p[k] = stored[k];
      }
  });
}

}  // namespace crease
