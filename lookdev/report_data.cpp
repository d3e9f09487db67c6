// SPDX-License-Identifier: Apache-2.0
#include "lookdev/report_data.h"

#include <cmath>
#include <cstdint>
#include <cstring>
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

std::uint32_t float_bits(float v) {
  if (std::isnan(v)) v = 0.0f;
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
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

std::string pack_planes(const std::vector<float>& planar, int planes, int width) {
  if (planes < 1 || planar.size() % std::size_t(planes) != 0)
    throw_processing("pack_planes: the values do not split into equal planes");
  if (width != 2 && width != 4) throw_processing("pack_planes: a value is 2 or 4 bytes");
  const std::size_t total = planar.size(), n = total / std::size_t(planes);
  std::vector<unsigned char> bytes(total * std::size_t(width));
  for (std::size_t p = 0; p < std::size_t(planes); ++p) {
    std::uint32_t previous = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = p * n + i;
      const std::uint32_t bits = width == 2 ? half_bits(planar[k]) : float_bits(planar[k]);
      // Differences of neighbours' bit patterns: small where the image is smooth, so that
      // deflate finds them; mod 2^16 for binary16.
      std::uint32_t delta = bits - previous;
      if (width == 2) delta &= 0xffffu;
      previous = bits;
      for (std::size_t b = 0; b < std::size_t(width); ++b)
        bytes[b * total + k] = (unsigned char)((delta >> (8 * b)) & 0xffu);
    }
  }
  uLongf size = compressBound(uLong(bytes.size()));
  std::vector<unsigned char> deflated(size);
  if (compress2(deflated.data(), &size, bytes.data(), uLong(bytes.size()), 6) != Z_OK)
    throw_processing("pack_planes: zlib could not deflate the values");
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
  return pack_planes(planar, 3, 4);
}

std::string encode_lut(const DisplayLut& lut) {
  const std::size_t n = lut.values.size() / 3;
  std::vector<float> planar(n * 3);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < 3; ++c) planar[c * n + i] = lut.values[i * 3 + c];
  return pack_planes(planar, 3, 2);
}

namespace {

const char* kind_name(ColourStep::Kind kind) {
  using Kind = ColourStep::Kind;
  switch (kind) {
    case Kind::matrix:
      return "matrix";
    case Kind::clamp:
      return "clamp";
    case Kind::log:
      return "log";
    case Kind::exp:
      return "exp";
    case Kind::power:
      return "power";
    case Kind::mon_curve_to_linear:
      return "mon_curve_to_linear";
    case Kind::mon_curve_to_encoded:
      return "mon_curve_to_encoded";
    case Kind::aces_glow_10:
      return "aces_glow_10";
    case Kind::aces_red_mod_10:
      return "aces_red_mod_10";
    case Kind::aces_dark_to_dim_10:
      return "aces_dark_to_dim_10";
    case Kind::table:
      return "table";
  }
  return "";
}

const char* negative_name(ColourStep::Negative negative) {
  using Negative = ColourStep::Negative;
  switch (negative) {
    case Negative::clamp:
      return "clamp";
    case Negative::mirror:
      return "mirror";
    case Negative::pass:
      return "pass";
    case Negative::linear:
      return "linear";
  }
  return "";
}

nlohmann::ordered_json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json program_json(const std::vector<ColourStep>& steps) {
  using Kind = ColourStep::Kind;
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const ColourStep& s : steps) {
    nlohmann::ordered_json j{{"op", kind_name(s.kind)}};
    switch (s.kind) {
      case Kind::matrix:
        j["m"] = s.matrix;
        break;
      case Kind::clamp:
        j["scale"] = s.scale;
        j["offset"] = s.offset;
        j["lo"] = finite_or_null(s.lo);
        j["hi"] = finite_or_null(s.hi);
        break;
      case Kind::log:
      case Kind::exp:
        j["base"] = s.base;
        break;
      case Kind::power:
        j["gamma"] = s.gamma;
        j["negative"] = negative_name(s.negative);
        break;
      case Kind::mon_curve_to_linear:
      case Kind::mon_curve_to_encoded:
        j["gamma"] = s.gamma;
        j["offset"] = s.curve_offset;
        j["negative"] = negative_name(s.negative);
        break;
      case Kind::table:
        j["x0"] = s.x0;
        j["x1"] = s.x1;
        j["values"] = s.table;
        break;
      case Kind::aces_glow_10:
      case Kind::aces_red_mod_10:
      case Kind::aces_dark_to_dim_10:
        break;
    }
    out.push_back(std::move(j));
  }
  return out;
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
