// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string_view>

namespace crease {

/// One code point of UTF-8 text and where the next one starts.
struct Utf8CodePoint {
  char32_t value = 0;   ///< U+FFFD when `well_formed` is false
  std::size_t end = 0;  ///< the byte just after it
  bool well_formed = false;
};

/// The code point starting at byte `at` of `text` (at < text.size()). A byte that does not begin
/// a well-formed sequence (a stray continuation byte, a truncated sequence, an overlong form, a
/// surrogate, a value beyond U+10FFFF) is U+FFFD on its own, one byte long, not well formed: text
/// drawn for people shows it as a box, and a file format that must hold exactly these bytes
/// (XML, Deadline's job files) can refuse it.
Utf8CodePoint utf8_code_point(std::string_view text, std::size_t at);

}  // namespace crease
