// SPDX-License-Identifier: Apache-2.0
// The heat map and the per-pixel differences against hand-computed values: the colour map's
// ends and stops, linear interpolation between stops, the scale strip's ramp and labels; |t − r|
// and |t − r| / (|r| + ε) at chosen pixels.
#include <cmath>

#include <gtest/gtest.h>

#include "nodes/error.h"
#include "nodes/image/bitmap_text.h"
#include "nodes/image/heat_map.h"
#include "nodes/image/image.h"
#include "nodes/image/pixel_difference.h"

namespace crease {
namespace {

TEST(HeatColour, EndsStopsAndInterpolationAreTheMagmaTable) {
  // The stops, 0x00 00 04 at 0 and 0xfc fd bf at 1, and one in the middle (0xb5 36 7a at 1/2).
  const auto black = heat_colour(0), white = heat_colour(1), mid = heat_colour(0.5f);
  EXPECT_FLOAT_EQ(black[2], 4 / 255.0f);
  EXPECT_FLOAT_EQ(white[0], 0xfc / 255.0f);
  EXPECT_FLOAT_EQ(white[2], 0xbf / 255.0f);
  EXPECT_FLOAT_EQ(mid[0], 0xb5 / 255.0f);
  // Halfway between the stops at 1/2 and 5/8: the mean of 0xb5 and 0xe5 in red.
  EXPECT_FLOAT_EQ(heat_colour(0.5625f)[0], (0xb5 + 0xe5) / 2 / 255.0f);
  // Clamped outside [0, 1]; NaN shows as no error.
  EXPECT_EQ(heat_colour(-3), black);
  EXPECT_EQ(heat_colour(7), white);
  EXPECT_EQ(heat_colour(std::nanf("")), black);
  // Brighter as the error grows (the map's luminance rises monotonically).
  float last = -1;
  for (int i = 0; i <= 64; ++i) {
    const auto c = heat_colour(float(i) / 64);
    const float y = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
    EXPECT_GT(y, last) << i;
    last = y;
  }
}

TEST(HeatMap, MapsTheFirstChannelAndAddsALabelledScale) {
  Image values(Rect::from_size(300, 10), 1);
  for (int x = 0; x < 300; ++x) values.at(x, 3, 0) = float(x) / 299;
  const Image out = heat_map_with_scale(values, "LDR-FLIP");
  const int s = 1;  // 300 / 256
  ASSERT_EQ(out.bounds(), Rect::from_size(300, 10 + 21 * s));
  EXPECT_EQ(out.at(150, 3, 0), heat_colour(150.0f / 299)[0]);
  EXPECT_EQ(out.at(150, 0, 0), heat_colour(0)[0]);
  // The ramp runs 0 → 1 from left to right, 2·s below the map.
  EXPECT_EQ(out.at(0, 10 + 2 * s, 0), heat_colour(0)[0]);
  EXPECT_EQ(out.at(299, 10 + 2 * s, 2), heat_colour(1)[2]);
  // The labels: "1" drawn at the right edge, as draw_text draws it on black.
  Image one(out.bounds(), 3);
  TextStyle style;
  draw_text(one, one.bounds(), 300 - text_width("1", s), 10 + 10 * s, "1", style);
  int ink = 0;
  for (int y = 10 + 10 * s; y < out.bounds().y1; ++y)
    for (int x = 290; x < 300; ++x) {
      EXPECT_EQ(out.at(x, y, 0), one.at(x, y, 0)) << x << "," << y;
      ink += one.at(x, y, 0) > 0;
    }
  EXPECT_GT(ink, 0);
  EXPECT_THROW(heat_map(Image(values.bounds(), 2), values, values.bounds()), Error);
}

TEST(PixelDifference, AbsoluteAndRelativeAreTheirFormulas) {
  Image r(Rect::from_size(2, 1), 3), t(Rect::from_size(2, 1), 3);
  r.at(0, 0, 0) = 0.5f, t.at(0, 0, 0) = 0.25f;
  r.at(1, 0, 1) = -2, t.at(1, 0, 1) = 1;
  Image a(r.bounds(), 3), rel(r.bounds(), 3);
  absolute_difference(a, r, t, r.bounds());
  relative_difference(rel, r, t, r.bounds(), 0.01f);
  EXPECT_FLOAT_EQ(a.at(0, 0, 0), 0.25f);
  EXPECT_FLOAT_EQ(a.at(1, 0, 1), 3);
  EXPECT_FLOAT_EQ(rel.at(0, 0, 0), 0.25f / 0.51f);
  EXPECT_FLOAT_EQ(rel.at(1, 0, 1), 3 / 2.01f);
  EXPECT_EQ(rel.at(0, 0, 2), 0);  // both black: no error, not NaN
  EXPECT_THROW(relative_difference(rel, r, t, r.bounds(), 0), Error);
  EXPECT_THROW(absolute_difference(a, r, t, Rect::from_size(3, 1)), Error);
}

}  // namespace
}  // namespace crease
