// SPDX-License-Identifier: Apache-2.0
#include "pipeline/job_text.h"

#include <cctype>
#include <cstdint>

#include <fmt/format.h>

#include "io/message_value.h"
#include "nodes/error.h"
#include "nodes/utf8.h"

namespace crease {

namespace {

[[noreturn]] void refuse(const JobText& value, const std::string& problem) {
  throw_bad_input(fmt::format("{} {}: {}", value.what, quote_for_message(value.text), problem));
}

bool is_token_character(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '%';
}

}  // namespace

void require_no_control_characters(const JobText& value) {
  for (std::size_t i = 0; i < value.text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(value.text[i]);
    if (byte < 0x20 || byte == 0x7f)
      refuse(value, fmt::format("holds a control character (byte 0x{:02x} at {}); a farm job file "
                                "cannot carry one (a line break would start a line of its own)",
                                byte, i));
  }
}

void require_unicode_text(const JobText& value, std::string_view file) {
  for (std::size_t i = 0; i < value.text.size();) {
    const Utf8CodePoint point = utf8_code_point(value.text, i);
    if (!point.well_formed)
      refuse(value, fmt::format("byte {} is not UTF-8, and {} hold Unicode text only", i, file));
    if (point.value == 0xFFFE || point.value == 0xFFFF)
      refuse(value, fmt::format("holds U+{:04X} at byte {}, which {} cannot hold",
                                std::uint32_t(point.value), i, file));
    i = point.end;
  }
}

void refuse_substitution_tokens(const JobText& value, char open, char close,
                                std::string_view engine) {
  const std::string& text = value.text;
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    std::size_t end = at + 1;
    while (end < text.size() && is_token_character(text[end])) ++end;
    if (end > at + 1 && end < text.size() && text[end] == close)
      refuse(value, fmt::format("holds {}, which {} would replace as one of its own tokens",
                                quote_for_message(std::string_view(text).substr(at, end + 1 - at)),
                                engine));
  }
}

}  // namespace crease
