// SPDX-License-Identifier: Apache-2.0
#include "io/png_structure.h"

#include <array>
#include <cstdint>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "io/message_value.h"
#include "nodes/error.h"

namespace crease {
namespace {

// The layout, from the PNG specification (ISO/IEC 15948, 5.2–5.3): an 8-byte signature, then
// chunks of a 4-byte big-endian length (at most 2³¹ − 1), a 4-byte type, the data and a 4-byte
// CRC, the last of type IEND.
constexpr std::array<unsigned char, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::uint32_t kMaxLength = 0x7fffffffu;

}  // namespace

void check_png_structure(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!in || ec) return;  // the reader that follows reports it
  std::array<unsigned char, 8> signature{};
  if (!in.read(reinterpret_cast<char*>(signature.data()), 8) || signature != kSignature) return;
  std::uintmax_t at = 8;
  for (;;) {
    std::array<unsigned char, 8> head{};
    if (size - at < 8 || !in.read(reinterpret_cast<char*>(head.data()), 8))
      return;  // no chunk header left: libpng reports the missing IEND itself
    const std::uint32_t length = std::uint32_t(head[0]) << 24 | std::uint32_t(head[1]) << 16 |
                                 std::uint32_t(head[2]) << 8 | std::uint32_t(head[3]);
    const std::string type(reinterpret_cast<const char*>(head.data() + 4), 4);
    const auto fail = [&](const std::string& why) {
      throw_bad_input(fmt::format("{}: not a valid PNG file: chunk {} at byte {} {}", path.string(),
                                  quote_for_message(type), at, why));
    };
    if (length > kMaxLength)
      fail(fmt::format("claims {} bytes, more than the format's {}", length, kMaxLength));
    const std::uintmax_t left = size - at - 8;
    if (std::uintmax_t(length) + 4 > left)
      fail(fmt::format("claims {} bytes (and its CRC), and the file has {} left", length, left));
    if (type == "IEND") return;
    at += 8 + std::uintmax_t(length) + 4;
    in.seekg(std::streamoff(at));
  }
}

}  // namespace crease
