// SPDX-License-Identifier: Apache-2.0
#include "io/number_text.h"

#include <charconv>

#include <fmt/format.h>

namespace crease {

std::string format_number(double value) {
  return fmt::format("{}", value);
}

std::optional<double> parse_number(std::string_view text) {
  // from_chars takes no leading '+'.
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  double value = 0;
  auto [end, err] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (err != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

}  // namespace crease
