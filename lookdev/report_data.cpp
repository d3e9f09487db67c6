// SPDX-License-Identifier: Apache-2.0
#include "lookdev/report_data.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include <Imath/half.h>
#include <zlib.h>

#include "nodes/error.h"

namespace crease::lookdev {

namespace {

std::uint16_t half_bits(float v) {
  if (std::isnan(v)) v = 0.0f;
  v = std::fmax(std::fmin(v, 65504.0f), -65504.0f);
  return Imath::half(v).bits();
}

std::string base64(const unsigned char* data, std::size_t size) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t a = data[i];
    const std::uint32_t b = i + 1 < size ? data[i + 1] : 0;
    const std::uint32_t c = i + 2 < size ? data[i + 2] : 0;
    const std::uint32_t n = (a << 16) | (b << 8) | c;
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < size ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < size ? kDigits[n & 63] : '=';
  }
  return out;
}

}  // namespace

std::string pack_half_planes(const std::vector<float>& planar, int planes) {
  if (planes < 1 || planar.size() % std::size_t(planes) != 0)
    throw_processing("pack_half_planes: the values do not split into equal planes");
  const std::size_t total = planar.size(), n = total / std::size_t(planes);
  std::vector<unsigned char> bytes(total * 2);
  for (std::size_t p = 0; p < std::size_t(planes); ++p) {
    std::uint16_t previous = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = p * n + i;
      const std::uint16_t bits = half_bits(planar[k]);
      const std::uint16_t delta = std::uint16_t(bits - previous);
      previous = bits;
      bytes[k] = (unsigned char)(delta & 0xff);
      bytes[total + k] = (unsigned char)(delta >> 8);
    }
  }
  uLongf size = compressBound(uLong(bytes.size()));
  std::vector<unsigned char> deflated(size);
  if (compress2(deflated.data(), &size, bytes.data(), uLong(bytes.size()), 6) != Z_OK)
    throw_processing("pack_half_planes: zlib could not deflate the values");
  return base64(deflated.data(), std::size_t(size));
}

std::string encode_rgb(const ConstImageView& image) {
  if (image.channels() < 3) throw_processing("encode_rgb: the image has fewer than 3 channels");
  const Rect& b = image.bounds();
  const std::size_t n = std::size_t(b.area());
  std::vector<float> planar(n * 3);
  std::size_t i = 0;
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x, ++i) {
      const float* p = image.pixel(x, y);
      for (std::size_t c = 0; c < 3; ++c) planar[c * n + i] = p[c];
    }
  return pack_half_planes(planar, 3);
}

std::string encode_lut(const DisplayLut& lut) {
  const std::size_t n = lut.values.size() / 3;
  std::vector<float> planar(n * 3);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < 3; ++c) planar[c * n + i] = lut.values[i * 3 + c];
  return pack_half_planes(planar, 3);
}

std::string script_json(const nlohmann::ordered_json& value) {
  const std::string text = value.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

std::string script_call(const std::string& name, const std::string& arguments) {
  return "creaseReport." + name + "(" + arguments + ");\n";
}

nlohmann::ordered_json report_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return nullptr;
  return v;
}

}  // namespace crease::lookdev
