// SPDX-License-Identifier: Apache-2.0
// The contact sheet: each tile where its row and column put it, the background between, the same
// result for any region split. Truth: positions worked out by hand.
#include <gtest/gtest.h>

#include "nodes/error.h"
#include "nodes/image/contact_sheet.h"
#include "nodes/image/image.h"

namespace crease {
namespace {

// A 3 × 2 tile (any origin) whose pixel (x, y) holds (k, x − x0, y − y0).
Image tile(int k, int x0, int y0) {
  Image t({x0, y0, x0 + 3, y0 + 2}, 4);
  for (int y = y0; y < y0 + 2; ++y)
    for (int x = x0; x < x0 + 3; ++x) {
      t.at(x, y, 0) = float(k);
      t.at(x, y, 1) = float(x - x0);
      t.at(x, y, 2) = float(y - y0);
    }
  return t;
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

}  // namespace
}  // namespace crease
