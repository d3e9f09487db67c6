// SPDX-License-Identifier: Apache-2.0
#include "io/frame_set.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "io/message_value.h"
#include "io/text_list.h"
#include "nodes/error.h"

namespace crease {

namespace {

constexpr std::int64_t kMaxFrames = 10'000'000;

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

/// An optionally negative integer at the start of `s`; advances `s` past it.
std::optional<std::int64_t> take_number(std::string_view& s) {
  std::size_t n = s.size() > 0 && s[0] == '-' ? 1 : 0;
  const std::size_t digits_start = n;
  while (n < s.size() && is_digit(s[n])) ++n;
  if (n == digits_start) return std::nullopt;
  std::int64_t value = 0;
  auto [end, err] = std::from_chars(s.data(), s.data() + n, value);
  if (err != std::errc() || end != s.data() + n) return std::nullopt;
  s.remove_prefix(n);
  return value;
}

[[noreturn]] void bad_set(std::string_view text, std::string_view item, std::string_view why) {
  throw_bad_input(
      fmt::format("frame set {}: {} {}; frame sets look like 1001-1100, 1-100x2 or "
                  "1,5,10-20",
                  quote_for_message(text), quote_for_message(item), why));
}

/// A frame token at `path[i]`: its length in characters and its padding, or nullopt.
struct Token {
  std::size_t length = 0;
  int padding = 0;
};

// A token's padding, refused beyond kMaxFramePadding: `%0999999999d` asked for a gigabyte of
// zeros per path, and `%04294967297d` overflowed an int to a small width.
int checked_padding(std::string_view token, std::string_view digits) {
  std::uint64_t padding = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), padding);
  if (ec != std::errc() || end != digits.data() + digits.size() || padding > kMaxFramePadding)
    throw_bad_input(fmt::format(
        "the frame token '{}' pads to {} digits; frame tokens pad to at most {}",
        token.size() > 40 ? std::string(token.substr(0, 40)) + "…" : std::string(token),
        ec == std::errc() ? std::to_string(padding) : std::string("too many"), kMaxFramePadding));
  return int(padding);
}

std::optional<Token> token_at(std::string_view path, std::size_t i) {
  const char c = path[i];
  if (c == '#' || c == '@') {
    std::size_t n = i;
    while (n < path.size() && path[n] == c) ++n;
    if (n - i > kMaxFramePadding) checked_padding(path.substr(i, n - i), std::to_string(n - i));
    return Token{n - i, int(n - i)};
  }
  if (c == '%') {
    std::size_t n = i + 1;
    while (n < path.size() && is_digit(path[n])) ++n;
    if (n >= path.size() || path[n] != 'd') return std::nullopt;
    std::string_view width = path.substr(i + 1, n - i - 1);
    // %d or %0Nd; a width without the 0 flag would pad with spaces, which no file name wants.
    if (!width.empty() && (width[0] != '0' || width.size() < 2)) return std::nullopt;
    const int padding = width.empty() ? 0 : checked_padding(path.substr(i, n - i + 1), width);
    return Token{n - i + 1, padding};
  }
  if (c == '$' && i + 1 < path.size() && path[i + 1] == 'F') {
    std::size_t n = i + 2;
    while (n < path.size() && is_digit(path[n])) ++n;
    if (n == i + 2 && n < path.size() &&
        (std::isalpha(static_cast<unsigned char>(path[n])) || path[n] == '_'))
      return std::nullopt;
    const int padding =
        n == i + 2 ? 0 : checked_padding(path.substr(i, n - i), path.substr(i + 2, n - i - 2));
    return Token{n - i, padding};
  }
  return std::nullopt;
}

std::string padded(int frame, int digits) {
  const std::string magnitude = std::to_string(frame < 0 ? -std::int64_t(frame) : frame);
  std::string text = frame < 0 ? "-" : "";
  if (std::size_t(std::max(0, digits)) > magnitude.size())
    text.append(std::size_t(digits) - magnitude.size(), '0');
  return text.append(magnitude);
}

/// `frames` in order, each once, by a least-significant-digit radix sort (two passes of 16 bits
/// over the frame with its sign bit flipped, whose unsigned order is the frames' order): time
/// linear in the count whatever the frames' spread. Under the sanitizers and the fuzzer's
/// instrumentation, sorting by comparison took 9.1 s for the 9,001,108 frames of
/// "71,5-9001112,5,71,5-9000" and over 12 s for the 5,001,154 of "7,51,-50091110,2-5001151,-00"
/// (the fuzzer's timeout both times).
void sort_unique(std::vector<int>& frames) {
  constexpr std::uint32_t kSign = 0x80000000u;
  std::vector<std::uint32_t> keys(frames.size()), sorted(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) keys[i] = std::uint32_t(frames[i]) ^ kSign;
  for (int shift : {0, 16}) {
    std::vector<std::size_t> start(65537, 0);
    for (std::uint32_t k : keys) ++start[((k >> shift) & 0xFFFFu) + 1];
    for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (std::uint32_t k : keys) sorted[start[(k >> shift) & 0xFFFFu]++] = k;
    keys.swap(sorted);
  }
  frames.clear();
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (i == 0 || keys[i] != keys[i - 1]) frames.push_back(int(keys[i] ^ kSign));
}

}  // namespace

std::vector<int> parse_frame_set(std::string_view text) {
  if (trim_blanks(text).empty())
    throw_bad_input("the frame set is empty; give frames such as 1001-1100");
  std::vector<int> frames;
  for (const std::string_view field : split_list(text)) {
    const std::string_view item = trim_blanks(field);
    if (item.empty()) bad_set(text, item, "is an empty item");
    std::string_view s = item;
    const auto first = take_number(s);
    if (!first) bad_set(text, item, "does not start with a frame number");
    std::int64_t last = *first, step = 1;
    if (!s.empty() && s[0] == '-') {
      s.remove_prefix(1);
      const auto end = take_number(s);
      if (!end) bad_set(text, item, "has no frame number after the '-'");
      last = *end;
      if (!s.empty() && s[0] == 'x') {
        s.remove_prefix(1);
        const auto by = take_number(s);
        if (!by || *by <= 0) bad_set(text, item, "needs a positive whole step after the 'x'");
        step = *by;
      }
    }
    if (!s.empty())
      bad_set(text, item, fmt::format("has {} after its frames", quote_for_message(s)));
    constexpr std::int64_t lo = std::numeric_limits<int>::min(),
                           hi = std::numeric_limits<int>::max();
    if (*first < lo || *first > hi || last < lo || last > hi)
      bad_set(text, item, "holds a frame number too large for a frame");
    if (last < *first) bad_set(text, item, "ends before it starts");
    if ((last - *first) / step + 1 + std::int64_t(frames.size()) > kMaxFrames)
      bad_set(text, item, fmt::format("makes more than {} frames", kMaxFrames));
    for (std::int64_t f = *first; f <= last; f += step) frames.push_back(int(f));
  }
  sort_unique(frames);
  return frames;
}

bool has_frame_token(std::string_view path) {
  for (std::size_t i = 0; i < path.size(); ++i)
    if (token_at(path, i)) return true;
  return false;
}

std::string expand_frame_path(std::string_view path, int frame) {
  std::string out;
  for (std::size_t i = 0; i < path.size();) {
    if (auto token = token_at(path, i)) {
      out += padded(frame, token->padding);
      i += token->length;
    } else {
      out += path[i++];
    }
  }
  return out;
}

}  // namespace crease
