// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/bitmap_text.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/utf8.h"

namespace crease {
namespace {

// The font, drawn for Crease: glyphs side by side in strips of up to twelve, one string per row of
// font pixels, '#' ink and '.' empty, one space between glyphs. The strips hold U+0020 to U+007E
// in order, then U+2026 (…), then the box drawn for every other code point.
constexpr int kStripGlyphs = 12;
constexpr const char* kStrips[] = {
    // ' ' '!' '"' '#' '$' '%' '&' ''' '(' ')' '*' '+'
    "..... ..#.. .#.#. .#.#. ..#.. ##... .##.. ..#.. ...#. .#... ..... .....",
    "..... ..#.. .#.#. .#.#. .#### ##..# #..#. ..#.. ..#.. ..#.. ..#.. ..#..",
    "..... ..#.. .#.#. ##### #.#.. ...#. #.#.. .#... .#... ...#. #.#.# ..#..",
    "..... ..#.. ..... .#.#. .###. ..#.. .#... ..... .#... ...#. .###. #####",
    "..... ..#.. ..... ##### ..#.# .#... #.#.# ..... .#... ...#. #.#.# ..#..",
    "..... ..... ..... .#.#. ####. #..## #..#. ..... ..#.. ..#.. ..#.. ..#..",
    "..... ..#.. ..... .#.#. ..#.. ...## .##.# ..... ...#. .#... ..... .....",
    "..... ..... ..... ..... ..... ..... ..... ..... ..... ..... ..... .....",
    "..... ..... ..... ..... ..... ..... ..... ..... ..... ..... ..... .....",
    // ',' '-' '.' '/' '0' '1' '2' '3' '4' '5' '6' '7'
    "..... ..... ..... ....# .###. ..#.. .###. ##### ...#. ##### ..##. #####",
    "..... ..... ..... ....# #...# .##.. #...# ...#. ..##. #.... .#... ....#",
    "..... ..... ..... ...#. #..## ..#.. ....# ..#.. .#.#. ####. #.... ...#.",
    "..... ##### ..... ..#.. #.#.# ..#.. ...#. ...#. #..#. ....# ####. ..#..",
    "..... ..... ..... .#... ##..# ..#.. ..#.. ....# ##### ....# #...# .#...",
    ".##.. ..... .##.. #.... #...# ..#.. .#... #...# ...#. #...# #...# .#...",
    ".##.. ..... .##.. #.... .###. .###. ##### .###. ...#. .###. .###. .#...",
    "..#.. ..... ..... ..... ..... ..... ..... ..... ..... ..... ..... .....",
    ".#... ..... ..... ..... ..... ..... ..... ..... ..... ..... ..... .....",
    // '8' '9' ':' ';' '<' '=' '>' '?' '@' 'A' 'B' 'C'
    ".###. .###. ..... ..... ...#. ..... .#... .###. .###. .###. ####. .###.",
    "#...# #...# .##.. .##.. ..#.. ..... ..#.. #...# #...# #...# #...# #...#",
    "#...# #...# .##.. .##.. .#... ##### ...#. ....# #.### #...# #...# #....",
    ".###. .#### ..... ..... #.... ..... ....# ...#. #.#.# ##### ####. #....",
    "#...# ....# .##.. .##.. .#... ##### ...#. ..#.. #.### #...# #...# #....",
    "#...# ...#. .##.. .##.. ..#.. ..... ..#.. ..... #.... #...# #...# #...#",
    ".###. .##.. ..... ..#.. ...#. ..... .#... ..#.. .#### #...# ####. .###.",
    "..... ..... ..... .#... ..... ..... ..... ..... ..... ..... ..... .....",
    "..... ..... ..... ..... ..... ..... ..... ..... ..... ..... ..... .....",
    // 'D' 'E' 'F' 'G' 'H' 'I' 'J' 'K' 'L' 'M' 'N' 'O'
    "###.. ##### ##### .###. #...# .###. ..### #...# #.... #...# #...# .###.",
    "#..#. #.... #.... #...# #...# ..#.. ...#. #..#. #.... ##.## #...# #...#",
    "#...# #.... #.... #.... #...# ..#.. ...#. #.#.. #.... #.#.# ##..# #...#",
    "#...# ####. ####. #.### ##### ..#.. ...#. ##... #.... #.#.# #.#.# #...#",
    "#...# #.... #.... #...# #...# ..#.. ...#. #.#.. #.... #...# #..## #...#",
    "#..#. #.... #.... #...# #...# ..#.. #..#. #..#. #.... #...# #...# #...#",
    "###.. ##### #.... .#### #...# .###. .##.. #...# ##### #...# #...# .###.",
    "..... ..... ..... ..... ..... ..... ..... ..... ..... ..... ..... .....",
    "..... ..... ..... ..... ..... ..... ..... ..... ..... ..... ..... .....",
    // 'P' 'Q' 'R' 'S' 'T' 'U' 'V' 'W' 'X' 'Y' 'Z' '['
    "####. .###. ####. .#### ##### #...# #...# #...# #...# #...# ##### .###.",
    "#...# #...# #...# #.... ..#.. #...# #...# #...# #...# #...# ....# .#...",
    "#...# #...# #...# #.... ..#.. #...# #...# #...# .#.#. .#.#. ...#. .#...",
    "####. #...# ####. .###. ..#.. #...# #...# #.#.# ..#.. ..#.. ..#.. .#...",
    "#.... #.#.# #.#.. ....# ..#.. #...# #...# #.#.# .#.#. ..#.. .#... .#...",
    "#.... #..#. #..#. ....# ..#.. #...# .#.#. #.#.# #...# ..#.. #.... .#...",
    "#.... .##.# #...# ####. ..#.. .###. ..#.. .#.#. #...# ..#.. ##### .###.",
    "..... ..... ..... ..... ..... ..... ..... ..... ..... ..... ..... .....",
    "..... ..... ..... ..... ..... ..... ..... ..... ..... ..... ..... .....",
    // '\' ']' '^' '_' '`' 'a' 'b' 'c' 'd' 'e' 'f' 'g'
    "#.... .###. ..#.. ..... .#... ..... #.... ..... ....# ..... ..##. .....",
    "#.... ...#. .#.#. ..... ..#.. ..... #.... ..... ....# ..... .#..# .....",
    ".#... ...#. #...# ..... ...#. .###. ####. .#### .#### .###. .#... .####",
    "..#.. ...#. ..... ..... ..... ....# #...# #.... #...# #...# ####. #...#",
    "...#. ...#. ..... ..... ..... .#### #...# #.... #...# ##### .#... #...#",
    "....# ...#. ..... ..... ..... #...# #...# #.... #...# #.... .#... #...#",
    "....# .###. ..... ..... ..... .#### ####. .#### .#### .#### .#... .####",
    "..... ..... ..... ##### ..... ..... ..... ..... ..... ..... ..... ....#",
    "..... ..... ..... ..... ..... ..... ..... ..... ..... ..... ..... .###.",
    // 'h' 'i' 'j' 'k' 'l' 'm' 'n' 'o' 'p' 'q' 'r' 's'
    "#.... ..#.. ...#. #.... .##.. ..... ..... ..... ..... ..... ..... .....",
    "#.... ..... ..... #.... ..#.. ..... ..... ..... ..... ..... ..... .....",
    "####. .##.. ..##. #..#. ..#.. ##.#. ####. .###. ####. .#### #.##. .####",
    "#...# ..#.. ...#. #.#.. ..#.. #.#.# #...# #...# #...# #...# ##..# #....",
    "#...# ..#.. ...#. ##... ..#.. #.#.# #...# #...# #...# #...# #.... .###.",
    "#...# ..#.. ...#. #.#.. ..#.. #.#.# #...# #...# #...# #...# #.... ....#",
    "#...# .###. ...#. #..#. .###. #.#.# #...# .###. ####. .#### #.... ####.",
    "..... ..... #..#. ..... ..... ..... ..... ..... #.... ....# ..... .....",
    "..... ..... .##.. ..... ..... ..... ..... ..... #.... ....# ..... .....",
    // 't' 'u' 'v' 'w' 'x' 'y' 'z' '{' '|' '}' '~' U+2026
    ".#... ..... ..... ..... ..... ..... ..... ...## ..#.. ##... ..... .....",
    ".#... ..... ..... ..... ..... ..... ..... ..#.. ..#.. ..#.. ..... .....",
    "####. #...# #...# #...# #...# #...# ##### ..#.. ..#.. ..#.. .#... .....",
    ".#... #...# #...# #...# .#.#. #...# ...#. .#... ..#.. ...#. #.#.# .....",
    ".#... #...# #...# #.#.# ..#.. #...# ..#.. ..#.. ..#.. ..#.. ...#. .....",
    ".#..# #...# .#.#. #.#.# .#.#. #...# .#... ..#.. ..#.. ..#.. ..... .....",
    "..##. .#### ..#.. .#.#. #...# .#### ##### ...## ..#.. ##... ..... #.#.#",
    "..... ..... ..... ..... ..... ....# ..... ..... ..#.. ..... ..... .....",
    "..... ..... ..... ..... ..... .###. ..... ..... ..#.. ..... ..... .....",
    // the box for every other code point
    "#####",
    "#...#",
    "#...#",
    "#...#",
    "#...#",
    "#...#",
    "#####",
    ".....",
    ".....",
};
constexpr int kGlyphCount = 97;  // 95 printable ASCII, the ellipsis, the box
constexpr int kEllipsis = 95, kBox = 96;

using Glyphs = std::array<std::array<std::uint8_t, kGlyphHeight>, kGlyphCount>;

// The strips as bits, checked while compiling: a strip row of the wrong length or a character
// other than '#', '.' and the separating space stops the build.
constexpr Glyphs parse_strips() {
  Glyphs glyphs{};
  constexpr int strip_count = (kGlyphCount + kStripGlyphs - 1) / kStripGlyphs;
  static_assert(sizeof(kStrips) / sizeof(kStrips[0]) == std::size_t(strip_count * kGlyphHeight));
  for (int g = 0; g < kGlyphCount; ++g) {
    const int strip = g / kStripGlyphs, column = g % kStripGlyphs;
    const int in_strip = std::min(kStripGlyphs, kGlyphCount - strip * kStripGlyphs);
    for (int r = 0; r < kGlyphHeight; ++r) {
      const char* row = kStrips[strip * kGlyphHeight + r];
      int length = 0;
      while (row[length] != 0) ++length;
      if (length != in_strip * (kGlyphWidth + 1) - 1) throw "a strip row has the wrong length";
      std::uint8_t bits = 0;
      for (int c = 0; c < kGlyphWidth; ++c) {
        const char p = row[column * (kGlyphWidth + 1) + c];
        if (p != '#' && p != '.') throw "a glyph pixel is neither '#' nor '.'";
        bits = std::uint8_t(bits << 1 | (p == '#' ? 1 : 0));
      }
      if (column + 1 < in_strip && row[column * (kGlyphWidth + 1) + kGlyphWidth] != ' ')
        throw "glyphs in a strip are separated by one space";
      glyphs[std::size_t(g)][std::size_t(r)] = bits;
    }
  }
  return glyphs;
}
constexpr Glyphs kGlyphs = parse_strips();

int glyph_index(char32_t c) {
  if (c >= 0x20 && c <= 0x7E) return int(c - 0x20);
  return c == 0x2026 ? kEllipsis : kBox;
}

// A code point and the byte just after it.
struct CodePoint {
  char32_t value;
  std::size_t end;
};

// UTF-8 as code points (nodes/utf8.h): a byte that does not begin a well-formed sequence is
// U+FFFD on its own.
std::vector<CodePoint> decode(std::string_view text) {
  std::vector<CodePoint> out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const Utf8CodePoint point = utf8_code_point(text, i);
    i = point.end;
    out.push_back({point.value, i});
  }
  return out;
}

void check_scale(int scale) {
  if (scale < 1 || scale > 64)
    throw_processing(fmt::format("text: scale {} is outside 1 to 64", scale));
}

std::int64_t width_of(std::size_t code_points, int scale) {
  if (code_points == 0) return 0;
  return std::int64_t(scale) * (std::int64_t(kGlyphAdvance) * std::int64_t(code_points) - 1);
}

}  // namespace

std::array<std::uint8_t, kGlyphHeight> glyph_rows(char32_t c) {
  return kGlyphs[std::size_t(glyph_index(c))];
}

int text_width(std::string_view text, int scale) {
  check_scale(scale);
  const std::int64_t w = width_of(decode(text).size(), scale);
  if (w > std::numeric_limits<int>::max()) throw_processing("text: too long to measure in pixels");
  return int(w);
}

int text_height(int scale) {
  check_scale(scale);
  return scale * kGlyphHeight;
}

std::string fit_text(std::string_view text, int max_width, int scale) {
  check_scale(scale);
  const std::vector<CodePoint> points = decode(text);
  if (width_of(points.size(), scale) <= std::int64_t(max_width)) return std::string(text);
  // k code points and the ellipsis: scale × (kGlyphAdvance × (k + 1) − 1) wide.
  const std::int64_t cells = (std::int64_t(max_width) / scale + 1) / kGlyphAdvance;
  if (max_width < 0 || cells < 1) return {};
  const std::size_t keep = std::size_t(cells - 1);  // < points.size(), since the text did not fit
  return std::string(text.substr(0, keep == 0 ? 0 : points[keep - 1].end)) + "\xE2\x80\xA6";
}

void draw_text(const ImageView& dst, const Rect& region, int x, int y, std::string_view text,
               const TextStyle& style) {
  check_scale(style.scale);
  if (dst.channels() < 3) throw_processing("text: the image needs three or more channels");
  const Rect clip = intersect(region, dst.bounds());
  if (clip.empty() || text.empty()) return;
  const std::int64_t s = style.scale, advance = s * kGlyphAdvance;
  // Sets the image pixels [x0, x1) × [y0, y1) inside the clip to `colour`.
  const auto fill = [&](std::int64_t x0, std::int64_t y0, std::int64_t x1, std::int64_t y1,
                        const std::array<float, 3>& colour) {
    const int cx0 = int(std::max<std::int64_t>(x0, clip.x0));
    const int cx1 = int(std::min<std::int64_t>(x1, clip.x1));
    const int cy0 = int(std::max<std::int64_t>(y0, clip.y0));
    const int cy1 = int(std::min<std::int64_t>(y1, clip.y1));
    for (int py = cy0; py < cy1; ++py)
      for (int px = cx0; px < cx1; ++px) {
        float* out = dst.pixel(px, py);
        out[0] = colour[0], out[1] = colour[1], out[2] = colour[2];
      }
  };
  const std::vector<CodePoint> points = decode(text);
  // The outline first, everywhere, so that no glyph's outline covers a neighbour's ink.
  for (int pass = style.outline ? 0 : 1; pass < 2; ++pass) {
    const std::int64_t margin = pass == 0 ? s : 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::int64_t gx = std::int64_t(x) + std::int64_t(i) * advance, gy = y;
      if (gx - margin >= clip.x1) break;  // this glyph and every later one start past the clip
      if (gx + kGlyphWidth * s + margin <= clip.x0) continue;
      const std::array<std::uint8_t, kGlyphHeight> rows = glyph_rows(points[i].value);
      for (int r = 0; r < kGlyphHeight; ++r)
        for (int c = 0; c < kGlyphWidth; ++c) {
          if (((rows[std::size_t(r)] >> (kGlyphWidth - 1 - c)) & 1) == 0) continue;
          const std::int64_t px = gx + c * s, py = gy + r * s;
          if (pass == 0)
            fill(px - s, py - s, px + 2 * s, py + 2 * s, style.outline_colour);
          else
            fill(px, py, px + s, py + s, style.colour);
        }
    }
  }
}

}  // namespace crease
