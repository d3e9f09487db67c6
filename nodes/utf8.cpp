// SPDX-License-Identifier: Apache-2.0
#include "nodes/utf8.h"

namespace crease {

Utf8CodePoint utf8_code_point(std::string_view text, std::size_t at) {
  const auto b = static_cast<unsigned char>(text[at]);
  int length = 0;
  char32_t value = 0, minimum = 0;
  if (b < 0x80) {
    length = 1, value = b;
  } else if (b >= 0xC2 && b <= 0xDF) {
    length = 2, value = b & 0x1Fu, minimum = 0x80;
  } else if (b >= 0xE0 && b <= 0xEF) {
    length = 3, value = b & 0x0Fu, minimum = 0x800;
  } else if (b >= 0xF0 && b <= 0xF4) {
    length = 4, value = b & 0x07u, minimum = 0x10000;
  }
  bool ok = length > 0 && at + std::size_t(length) <= text.size();
  for (int k = 1; ok && k < length; ++k) {
    const auto next = static_cast<unsigned char>(text[at + std::size_t(k)]);
    ok = (next & 0xC0u) == 0x80u;
    value = value << 6 | (next & 0x3Fu);
  }
  ok = ok && value >= minimum && value <= 0x10FFFF && !(value >= 0xD800 && value <= 0xDFFF);
  if (!ok) return {0xFFFD, at + 1, false};
  return {value, at + std::size_t(length), true};
}

}  // namespace crease
