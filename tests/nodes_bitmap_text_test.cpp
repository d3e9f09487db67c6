// SPDX-License-Identifier: Apache-2.0
// Text drawn with Crease's bitmap font: the glyphs as designed (one written out again here, row by
// row), no two printable characters alike, the documented widths and heights, pixels placed from
// the glyph bits at any scale, clipping at the image and region edges without writing outside,
// the outline, and truncation with "…".
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "nodes/error.h"
#include "nodes/image/bitmap_text.h"
#include "nodes/image/image.h"

namespace crease {
namespace {

constexpr float kBackground = -1.0f;
const std::array<float, 3> kInk{0.25f, 0.5f, 0.75f};

bool ink_bit(const std::array<std::uint8_t, kGlyphHeight>& rows, int column, int row) {
  return ((rows[std::size_t(row)] >> (kGlyphWidth - 1 - column)) & 1) != 0;
}

// Whether image pixel (x, y) is ink for text of these code points drawn at (x0, y0) and `scale`,
// worked out from the glyph bits alone.
bool expected_ink(const std::u32string& text, int x0, int y0, int scale, int x, int y) {
  if (x < x0 || y < y0) return false;
  const int cell = (x - x0) / (kGlyphAdvance * scale);
  const int column = (x - x0) % (kGlyphAdvance * scale) / scale, row = (y - y0) / scale;
  if (cell >= int(text.size()) || column >= kGlyphWidth || row >= kGlyphHeight) return false;
  return ink_bit(glyph_rows(text[std::size_t(cell)]), column, row);
}

bool is_ink(const Image& image, int x, int y) {
  return image.at(x, y, 0) == kInk[0] && image.at(x, y, 1) == kInk[1] &&
         image.at(x, y, 2) == kInk[2];
}

TextStyle ink(int scale) {
  TextStyle style;
  style.scale = scale;
  style.colour = kInk;
  return style;
}

TEST(BitmapText, CapitalAIsTheGlyphAsDesigned) {
  // .###.
  // #...#
  // #...#
  // #####
  // #...#
  // #...#
  // #...#
  // (two empty descender rows)
  const std::array<std::uint8_t, kGlyphHeight> a{0b01110, 0b10001, 0b10001, 0b11111, 0b10001,
                                                 0b10001, 0b10001, 0,       0};
  EXPECT_EQ(glyph_rows(U'A'), a);
  // g hangs into the descender rows: ....# then .###.
  EXPECT_EQ(glyph_rows(U'g')[7], 0b00001);
  EXPECT_EQ(glyph_rows(U'g')[8], 0b01110);
  // The ellipsis: three dots on the line.
  const std::array<std::uint8_t, kGlyphHeight> dots{0, 0, 0, 0, 0, 0, 0b10101, 0, 0};
  EXPECT_EQ(glyph_rows(U'\u2026'), dots);
}

TEST(BitmapText, EveryPrintableGlyphIsDistinctAndOnlySpaceIsEmpty) {
  std::set<std::array<std::uint8_t, kGlyphHeight>> seen;
  for (char32_t c = 0x20; c <= 0x7E; ++c) {
    const auto rows = glyph_rows(c);
    int ink = 0;
    for (std::uint8_t r : rows) {
      EXPECT_EQ(r & ~0x1Fu, 0u) << "glyph " << char(c) << " is wider than five pixels";
      ink += __builtin_popcount(r);
    }
    if (c == U' ')
      EXPECT_EQ(ink, 0);
    else
      EXPECT_GT(ink, 0) << char(c);
    EXPECT_TRUE(seen.insert(rows).second) << char(c) << " looks like an earlier glyph";
  }
  // The ellipsis and the box are glyphs of their own too.
  EXPECT_TRUE(seen.insert(glyph_rows(U'\u2026')).second);
  const auto box = glyph_rows(U'\u00e9');
  EXPECT_TRUE(seen.insert(box).second);
  // Every other code point, controls included, is the box.
  for (char32_t c : {U'\0', U'\n', U'\t', char32_t(0x7F), U'\u00e9', U'\u4e2d', U'\U0001F600'})
    EXPECT_EQ(glyph_rows(c), box);
}

TEST(BitmapText, WidthsAndHeightsAreAsDocumented) {
  EXPECT_EQ(text_width("", 1), 0);
  EXPECT_EQ(text_width("A", 1), 5);
  EXPECT_EQ(text_width("AB", 1), 11);
  EXPECT_EQ(text_width("AB", 3), 33);
  EXPECT_EQ(text_width("no detail", 2), 2 * (6 * 9 - 1));
  // One glyph per code point: é is two bytes, … three, an emoji four; a stray byte is one glyph.
  EXPECT_EQ(text_width("\xc3\xa9", 1), 5);
  EXPECT_EQ(text_width("\xe2\x80\xa6", 1), 5);
  EXPECT_EQ(text_width("\xf0\x9f\x98\x80x", 1), 11);
  EXPECT_EQ(text_width("\xff\xc3", 1), 11);
  EXPECT_EQ(text_height(1), 9);
  EXPECT_EQ(text_height(4), 36);
  EXPECT_THROW(text_width("A", 0), Error);
  EXPECT_THROW(text_height(65), Error);
}

TEST(BitmapText, DrawsTheGlyphBitsAtEveryScale) {
  const std::string text = "Ag|~\xc3\xa9";
  const std::u32string points = U"Ag|~\u00e9";
  for (int scale : {1, 2, 3}) {
    Image image(Rect{-5, -3, 60, 40}, 3, kBackground);
    draw_text(image, image.bounds(), 2, 4, text, ink(scale));
    int ink_pixels = 0;
    for (int y = -3; y < 40; ++y)
      for (int x = -5; x < 60; ++x) {
        const bool want = expected_ink(points, 2, 4, scale, x, y);
        ink_pixels += want;
        if (want)
          EXPECT_TRUE(is_ink(image, x, y)) << x << "," << y << " scale " << scale;
        else
          EXPECT_EQ(image.at(x, y, 0), kBackground) << x << "," << y << " scale " << scale;
      }
    EXPECT_GT(ink_pixels, 0);
    // All the ink lies in the text_width × text_height box at (2, 4).
    const Rect box{2, 4, 2 + text_width(text, scale), 4 + text_height(scale)};
    for (int y = -3; y < 40; ++y)
      for (int x = -5; x < 60; ++x)
        EXPECT_TRUE(!is_ink(image, x, y) || box.contains(x, y)) << x << "," << y;
  }
}

TEST(BitmapText, LeavesOtherChannelsAndNeedsThree) {
  Image image(Rect::from_size(8, 10), 4, kBackground);
  draw_text(image, image.bounds(), 0, 0, "H", ink(1));
  EXPECT_TRUE(is_ink(image, 0, 0));
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 8; ++x) EXPECT_EQ(image.at(x, y, 3), kBackground);
  Image grey(Rect::from_size(8, 10), 2);
  EXPECT_THROW(draw_text(grey, grey.bounds(), 0, 0, "H", ink(1)), Error);
}

// A view into the middle of a larger buffer: the guard band round it must stay untouched.
TEST(BitmapText, ClipsAtTheImageEdgeWithoutWritingOutside) {
  const std::string text = "Wrinkle?";
  for (int scale : {1, 2}) {
    Image buffer(Rect::from_size(40, 30), 3, kBackground);
    // The view: pixels (10..29, 10..19) of the buffer, with bounds (100, 200)-(120, 210).
    const ImageView view(buffer.pixel(10, 10), Rect{100, 200, 120, 210}, 3,
                         buffer.view().row_stride(), buffer.view().pixel_stride());
    for (int x : {80, 95, 110, 119, 120, -1000000})
      for (int y : {190, 197, 205, 210})
        draw_text(view, Rect{-100000, -100000, 100000, 100000}, x, y, text, ink(scale));
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x)
        if (x < 10 || x >= 30 || y < 10 || y >= 20) {
          ASSERT_EQ(buffer.at(x, y, 0), kBackground) << x << "," << y;
        }

    // Each pixel inside is what a drawing on an image large enough to hold all the text has.
    Image small(Rect{100, 200, 120, 210}, 3, kBackground),
        large(Rect{0, 150, 200, 260}, 3, kBackground);
    draw_text(small, small.bounds(), 95, 197, text, ink(scale));
    draw_text(large, large.bounds(), 95, 197, text, ink(scale));
    for (int y = 200; y < 210; ++y)
      for (int x = 100; x < 120; ++x) EXPECT_EQ(small.at(x, y, 1), large.at(x, y, 1));
  }
  // Positions far outside, and a huge one, write nothing.
  Image image(Rect::from_size(10, 10), 3, kBackground);
  draw_text(image, image.bounds(), 2147483600, 0, text, ink(64));
  draw_text(image, image.bounds(), -2147483600, -2147483600, text, ink(64));
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) EXPECT_EQ(image.at(x, y, 0), kBackground);
}

TEST(BitmapText, AnyRegionSplitGivesTheWhole) {
  TextStyle style = ink(2);
  style.outline = true;
  Image whole(Rect::from_size(50, 30), 3, kBackground), parts(whole.bounds(), 3, kBackground);
  draw_text(whole, whole.bounds(), 1, 3, "key_left", style);
  for (const Rect& r : {Rect{0, 0, 17, 11}, Rect{17, 0, 50, 11}, Rect{0, 11, 50, 30}})
    draw_text(parts, r, 1, 3, "key_left", style);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 50; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(parts.at(x, y, c), whole.at(x, y, c));
  // A region draws nothing outside itself.
  Image only(whole.bounds(), 3, kBackground);
  draw_text(only, Rect{0, 0, 10, 10}, 1, 3, "key_left", style);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 50; ++x)
      if (x >= 10 || y >= 10) {
        EXPECT_EQ(only.at(x, y, 0), kBackground);
      }
}

TEST(BitmapText, TheOutlineSurroundsTheInk) {
  // '.' at scale 1 from (0, 0): ink (1..2, 5..6); the outline is the ring (0..3, 4..7) round it.
  TextStyle style = ink(1);
  style.outline = true;
  style.outline_colour = {9, 9, 9};
  Image image(Rect::from_size(8, 10), 3, kBackground);
  draw_text(image, image.bounds(), 0, 0, ".", style);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 8; ++x) {
      const bool dot = x >= 1 && x <= 2 && y >= 5 && y <= 6;
      const bool ring = !dot && x <= 3 && y >= 4 && y <= 7;
      const float want = dot ? kInk[0] : ring ? 9.0f : kBackground;
      EXPECT_EQ(image.at(x, y, 0), want) << x << "," << y;
    }
}

TEST(BitmapText, FitTextCutsWithAnEllipsis) {
  // "synthesized": 11 glyphs, 65 px at scale 1.
  EXPECT_EQ(fit_text("synthesized", 65, 1), "synthesized");
  EXPECT_EQ(fit_text("synthesized", 64, 1), "synthesiz\xe2\x80\xa6");  // 10 glyphs, 59 px
  EXPECT_EQ(fit_text("synthesized", 59, 1), "synthesiz\xe2\x80\xa6");
  EXPECT_EQ(fit_text("synthesized", 58, 1), "synthesi\xe2\x80\xa6");
  EXPECT_EQ(fit_text("synthesized", 22, 2), "s\xe2\x80\xa6");  // 2 × 11
  EXPECT_EQ(fit_text("synthesized", 5, 1), "\xe2\x80\xa6");
  EXPECT_EQ(fit_text("synthesized", 4, 1), "");
  EXPECT_EQ(fit_text("synthesized", -3, 1), "");
  EXPECT_EQ(fit_text("", 0, 1), "");
  // Cuts fall between code points, and stray bytes are kept as they are.
  EXPECT_EQ(fit_text("\xc3\xa9\xc3\xa9\xc3\xa9", 11, 1), "\xc3\xa9\xe2\x80\xa6");
  EXPECT_EQ(fit_text("\xff\xfe\xfd", 11, 1), "\xff\xe2\x80\xa6");
  for (int width = 0; width < 80; ++width)
    EXPECT_LE(text_width(fit_text("no detail, synthesized", width, 1), 1), width);
}

}  // namespace
}  // namespace crease
