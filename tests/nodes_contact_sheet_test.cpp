// SPDX-License-Identifier: Apache-2.0
// The contact sheet: each tile where its row and column put it, the background between, the same
// result for any region split; with labels, the strips' sizes, the labels drawn where the header
// says and cut with "…" when too long, and no labels giving the sheet without them. Truth:
// positions worked out by hand.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "nodes/error.h"
#include "nodes/image/bitmap_text.h"
#include "nodes/image/contact_sheet.h"
#include "nodes/image/image.h"

namespace crease {
namespace {

// A width × height tile of `channels` channels (any origin) whose pixel (x, y) holds
// (k, x − x0, y − y0).
Image numbered_tile(int k, int x0, int y0, int width, int height, int channels) {
  Image t({x0, y0, x0 + width, y0 + height}, channels);
  for (int y = y0; y < y0 + height; ++y)
    for (int x = x0; x < x0 + width; ++x) {
      t.at(x, y, 0) = float(k);
      t.at(x, y, 1) = float(x - x0);
      t.at(x, y, 2) = float(y - y0);
    }
  return t;
}

// A 3 × 2 RGBA tile.
Image tile(int k, int x0, int y0) {
  return numbered_tile(k, x0, y0, 3, 2, 4);
}

TEST(ContactSheet, PlacesTilesRowByRowWithGaps) {
  std::vector<Image> tiles;
  for (int k = 0; k < 5; ++k) tiles.push_back(tile(k, 10 * k, -k));
  std::vector<ConstImageView> views(tiles.begin(), tiles.end());
  ContactSheetOptions options;
  options.columns = 2;
  options.gap = 1;
  options.background = {-1, -2, -3};
  const Rect bounds = contact_sheet_bounds(5, 3, 2, options);
  // 2 columns: 1 + 2 × (3 + 1) = 9 wide; 3 rows: 1 + 3 × (2 + 1) = 10 high.
  EXPECT_EQ(bounds, Rect::from_size(9, 10));
  Image sheet(bounds, 3);
  contact_sheet(sheet, views, bounds, options);
  // Tile 3 (row 1, column 1) starts at (1 + 4, 1 + 3) = (5, 4).
  EXPECT_EQ(sheet.at(5, 4, 0), 3.0f);
  EXPECT_EQ(sheet.at(7, 5, 1), 2.0f);
  EXPECT_EQ(sheet.at(7, 5, 2), 1.0f);
  // Tile 4 is alone on row 2; beside it, and in the gaps, the background.
  EXPECT_EQ(sheet.at(1, 7, 0), 4.0f);
  EXPECT_EQ(sheet.at(6, 7, 0), -1.0f);
  EXPECT_EQ(sheet.at(4, 1, 1), -2.0f);
  EXPECT_EQ(sheet.at(0, 0, 2), -3.0f);

  // Any region split gives the same pixels.
  Image parts(bounds, 3);
  contact_sheet(parts, views, {0, 0, 9, 4}, options);
  contact_sheet(parts, views, {0, 4, 9, 10}, options);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 9; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(parts.at(x, y, c), sheet.at(x, y, c));
}

TEST(ContactSheet, TilesOfDifferentSizesAreAnError) {
  const Image a = tile(0, 0, 0);
  const Image b(Rect::from_size(4, 2), 3);
  Image sheet(Rect::from_size(20, 10), 3);
  EXPECT_THROW(contact_sheet(sheet, {a, b}, sheet.bounds(), {}), Error);
}

// A 20 × 12 RGB tile.
Image big_tile(int k, int x0, int y0) {
  return numbered_tile(k, x0, y0, 20, 12, 3);
}

ContactSheetOptions labelled() {
  ContactSheetOptions options;
  options.columns = 2;
  options.gap = 2;
  options.background = {-1, -2, -3};
  options.label_scale = 1;
  options.label_colour = {7, 8, 9};
  options.column_labels = {"A", "toolong"};
  options.row_labels = {"r0", "row1"};
  return options;
}

TEST(ContactSheet, LabelStripsHoldTheLabelsWhereTheLayoutSays) {
  std::vector<Image> tiles;
  for (int k = 0; k < 3; ++k) tiles.push_back(big_tile(k, 5 * k, 3 - k));
  std::vector<ConstImageView> views(tiles.begin(), tiles.end());
  const ContactSheetOptions options = labelled();
  // Column header: a 9-pixel line of text and the gap. Row header: "row1" (4 glyphs, 23 px) and
  // the gap.
  const ContactSheetLayout layout = contact_sheet_layout(3, 20, 12, options);
  EXPECT_EQ(layout.column_header_height, 9 + 2);
  EXPECT_EQ(layout.row_header_width, 23 + 2);
  EXPECT_EQ(layout.rows, 2);
  // 25 + 2 + 2 × 22 = 71 wide; 11 + 2 + 2 × 14 = 41 high.
  EXPECT_EQ(layout.bounds, Rect::from_size(71, 41));
  EXPECT_EQ(contact_sheet_bounds(3, 20, 12, options), layout.bounds);

  Image sheet(layout.bounds, 3);
  contact_sheet(sheet, views, layout.bounds, options);

  // The expected sheet, built by hand: the background, the tiles at (27 + 22 column, 13 + 14 row),
  // the labels drawn on their own at the documented places.
  Image want(layout.bounds, 3);
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 71; ++x)
      for (int c = 0; c < 3; ++c) want.at(x, y, c) = options.background[std::size_t(c)];
  for (int k = 0; k < 3; ++k)
    for (int ty = 0; ty < 12; ++ty)
      for (int tx = 0; tx < 20; ++tx)
        for (int c = 0; c < 3; ++c)
          want.at(27 + 22 * (k % 2) + tx, 13 + 14 * (k / 2) + ty, c) =
              tiles[std::size_t(k)].at(5 * k + tx, 3 - k + ty, c);
  TextStyle style;
  style.colour = options.label_colour;
  // "A" (5 px) centred over column 0 (x 27..46): at 27 + (20 − 5) / 2 = 34, y = gap = 2.
  draw_text(want, want.bounds(), 34, 2, "A", style);
  // "toolong" is 41 px, wider than the tile: cut to "to…" (17 px) at 49 + (20 − 17) / 2 = 50.
  draw_text(want, want.bounds(), 50, 2, "to\xe2\x80\xa6", style);
  // Row labels at x = gap, centred on their rows: y = 13 + (12 − 9) / 2 = 14, and 28.
  draw_text(want, want.bounds(), 2, 14, "r0", style);
  draw_text(want, want.bounds(), 2, 28, "row1", style);
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 71; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(sheet.at(x, y, c), want.at(x, y, c)) << x << "," << y;

  // Some pixels by hand: the top of "A" (.###.) on row 2 at x 35..37, the ellipsis's first dot
  // on the text's line (row 2 + 6) at x 50 + 12, and tile 2's first pixel at (27, 27).
  EXPECT_EQ(sheet.at(34, 2, 0), -1.0f);
  EXPECT_EQ(sheet.at(35, 2, 0), 7.0f);
  EXPECT_EQ(sheet.at(37, 2, 2), 9.0f);
  EXPECT_EQ(sheet.at(62, 8, 1), 8.0f);
  EXPECT_EQ(sheet.at(63, 8, 1), -2.0f);
  EXPECT_EQ(sheet.at(64, 8, 1), 8.0f);
  EXPECT_EQ(sheet.at(27, 27, 0), 2.0f);
  EXPECT_EQ(sheet.at(27, 27, 1), 0.0f);

  // One thread gives the same pixels as all of them.
  Image serial(layout.bounds, 3);
  {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    contact_sheet(serial, views, layout.bounds, options);
  }
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 71; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(serial.at(x, y, c), sheet.at(x, y, c));

  // Any region split gives the same pixels, labels included.
  Image parts(layout.bounds, 3);
  for (const Rect& r : {Rect{0, 0, 71, 5}, Rect{0, 5, 40, 41}, Rect{40, 5, 71, 41}})
    contact_sheet(parts, views, r, options);
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 71; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(parts.at(x, y, c), sheet.at(x, y, c));
}

TEST(ContactSheet, RowLabelWidthCapsTheStripAndCutsTheLabels) {
  ContactSheetOptions options = labelled();
  options.column_labels.clear();
  options.row_label_width = 11;  // two glyphs: "r0" fits, "row1" becomes "r…"
  const ContactSheetLayout layout = contact_sheet_layout(3, 20, 12, options);
  EXPECT_EQ(layout.column_header_height, 0);
  EXPECT_EQ(layout.row_header_width, 11 + 2);
  EXPECT_EQ(layout.bounds, Rect::from_size(13 + 2 + 44, 2 + 28));
  std::vector<Image> tiles;
  for (int k = 0; k < 3; ++k) tiles.push_back(big_tile(k, 0, 0));
  std::vector<ConstImageView> views(tiles.begin(), tiles.end());
  Image sheet(layout.bounds, 3), want(layout.bounds, 3);
  contact_sheet(sheet, views, layout.bounds, options);
  ContactSheetOptions bare = options;
  bare.row_labels = {"  ", ""};  // two spaces: the same 11-pixel strip, with nothing drawn
  contact_sheet(want, views, layout.bounds, bare);
  TextStyle style;
  style.colour = options.label_colour;
  draw_text(want, want.bounds(), 2, 2 + 1, "r0", style);
  draw_text(want, want.bounds(), 2, 16 + 1, "r\xe2\x80\xa6", style);
  for (int y = 0; y < layout.bounds.y1; ++y)
    for (int x = 0; x < layout.bounds.x1; ++x) ASSERT_EQ(sheet.at(x, y, 0), want.at(x, y, 0));
}

TEST(ContactSheet, NoLabelsIsTheSheetWithoutThem) {
  std::vector<Image> tiles;
  for (int k = 0; k < 5; ++k) tiles.push_back(tile(k, k, 0));
  std::vector<ConstImageView> views(tiles.begin(), tiles.end());
  ContactSheetOptions plain;
  plain.columns = 2;
  plain.gap = 1;
  ContactSheetOptions other = plain;  // label settings, but no labels
  other.label_scale = 5;
  other.label_colour = {3, 3, 3};
  other.row_label_width = 7;
  const ContactSheetLayout layout = contact_sheet_layout(5, 3, 2, other);
  EXPECT_EQ(layout.column_header_height, 0);
  EXPECT_EQ(layout.row_header_width, 0);
  EXPECT_EQ(layout.bounds, contact_sheet_bounds(5, 3, 2, plain));
  Image a(layout.bounds, 3), b(layout.bounds, 3);
  contact_sheet(a, views, layout.bounds, plain);
  contact_sheet(b, views, layout.bounds, other);
  for (int y = 0; y < layout.bounds.y1; ++y)
    for (int x = 0; x < layout.bounds.x1; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(a.at(x, y, c), b.at(x, y, c));
}

TEST(ContactSheet, MoreLabelsThanColumnsOrRowsAreAnError) {
  const Image a = tile(0, 0, 0), b = tile(1, 0, 0);
  ContactSheetOptions options;
  options.columns = 2;
  options.column_labels = {"a", "b", "c"};
  EXPECT_THROW(contact_sheet_bounds(2, 3, 2, options), Error);
  Image sheet(Rect::from_size(40, 40), 3);
  EXPECT_THROW(contact_sheet(sheet, {a, b}, sheet.bounds(), options), Error);
  options.column_labels.clear();
  options.row_labels = {"one", "two"};
  EXPECT_THROW(contact_sheet_bounds(2, 3, 2, options), Error);
  options.row_labels = {"one"};
  options.label_scale = 0;
  EXPECT_THROW(contact_sheet_bounds(2, 3, 2, options), Error);
}

}  // namespace
}  // namespace crease
