// SPDX-License-Identifier: Apache-2.0
#include "io/message_value.h"

#include <fmt/format.h>

#include "nodes/utf8.h"

namespace crease {

namespace {

constexpr std::size_t kWhole = 200;  // values up to this many bytes are shown whole
constexpr std::size_t kShown = 160;  // otherwise this many

}  // namespace

std::string quote_for_message(std::string_view value) {
  const bool cut = value.size() > kWhole;
  const std::string_view shown = cut ? value.substr(0, kShown) : value;
  std::string text = "'";
  for (std::size_t i = 0; i < shown.size();) {
    const auto byte = static_cast<unsigned char>(shown[i]);
    const Utf8CodePoint point = utf8_code_point(shown, i);
    if (byte == '\n') {
      text += "\\n";
    } else if (byte == '\r') {
      text += "\\r";
    } else if (byte == '\t') {
      text += "\\t";
    } else if (byte < 0x20 || byte == 0x7f || !point.well_formed) {
      // A sequence cut by kShown reads as bytes too; that only happens in a cut value.
      text += fmt::format("\\x{:02x}", byte);
    } else {
      text.append(shown.substr(i, point.end - i));
    }
    i = point.end;
  }
  text += "'";
  if (cut) text += fmt::format("... ({} bytes)", value.size());
  return text;
}

}  // namespace crease
