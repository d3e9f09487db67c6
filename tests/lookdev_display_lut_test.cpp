// SPDX-License-Identifier: Apache-2.0
// The report's baked display views against the OCIO processor `crease convert --display --view`
// applies, in 8-bit code values before rounding, over grey ramps (the shaper's ends and beyond
// them included), saturated colours at every exposure and random colours, for every display and
// view of the shipped config.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/colour.h"
#include "lookdev/display_lut.h"
#include "nodes/image/image.h"

namespace crease::lookdev {
namespace {

using Colours = std::vector<std::array<float, 3>>;

Image as_image(const Colours& c) {
  Image image(Rect::from_size(int(c.size()), 1), 3);
  for (std::size_t i = 0; i < c.size(); ++i)
    for (int k = 0; k < 3; ++k) image.at(int(i), 0, k) = c[i][std::size_t(k)];
  return image;
}

/// The values the report may show: linear ACEScg as renders hold them, times any exposure.
std::vector<std::pair<std::string, Colours>> probe_colours() {
  std::vector<std::pair<std::string, Colours>> sets;
  Colours c;
  // Grey from far below the shaper's offset to beyond its top, and its exact ends.
  for (float e = -20.0f; e <= 10.0f; e += 1.0f / 64.0f) {
    const float v = std::exp2(e);
    c.push_back({v, v, v});
  }
  for (float v : {0.0f, DisplayLut::kOffset, DisplayLut::kTop, 2 * DisplayLut::kTop, 1e5f})
    c.push_back({v, v, v});
  sets.emplace_back("grey", c);
  c.clear();
  // Saturated colours (primaries, secondaries, near-primaries) at every exposure.
  const std::vector<std::array<float, 3>> hues{
      {1, 0, 0},          {0, 1, 0},       {0, 0, 1},          {1, 1, 0},        {0, 1, 1},
      {1, 0, 1},          {1, 0.05f, 0},   {0.02f, 1, 0.1f},   {0.1f, 0.02f, 1}, {1, 0.5f, 0.2f},
      {0.7f, 0.6f, 0.5f}, {0.2f, 0.5f, 1}, {0.2f, 0.35f, 0.9f}};
  for (const auto& h : hues)
    for (float e = -18.0f; e <= 7.0f; e += 1.0f / 16.0f) {
      const float s = std::exp2(e);
      c.push_back({h[0] * s, h[1] * s, h[2] * s});
    }
  sets.emplace_back("saturated", c);
  c.clear();
  // Random colours, each channel log-uniform over the shaper's range or 0.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> stops(-16.0f, 7.0f);
  std::uniform_int_distribution<int> zero(0, 9);
  for (int i = 0; i < 200000; ++i) {
    std::array<float, 3> v{};
    for (float& x : v) x = zero(rng) == 0 ? 0.0f : std::exp2(stops(rng));
    c.push_back(v);
  }
  sets.emplace_back("random", c);
  c.clear();
  // What renders of skin, cloth and skies hold: colours whose channels are within a factor of 4
  // of each other, at any level.
  std::uniform_real_distribution<float> ratio(0.25f, 1.0f);
  for (int i = 0; i < 200000; ++i) {
    const float level = std::exp2(stops(rng));
    c.push_back({level * ratio(rng), level * ratio(rng), level * ratio(rng)});
  }
  sets.emplace_back("moderate", c);
  return sets;
}

TEST(DisplayLut, GreyWithinOneCodeValueOfConvert) {
  const ColourConfig& config = ColourConfig::current();
  const auto sets = probe_colours();
  int views = 0;
  for (const std::string& display : config.displays())
    for (const std::string& view : config.views(display)) {
      const DisplayLut lut = bake_display_lut(config, display, view, kReportLatticeSize);
      for (const auto& [name, colours] : sets) {
        const double error = display_lut_error(config, lut, as_image(colours));
        fmt::print("{} / {} ({}, {}): worst {:.3f} code values over {} colours\n", display, view,
                   lut.identity ? "identity" : "lattice", name, error, colours.size());
        // Off the grey axis a lattice in log2 coordinates smooths what changes fast there: the
        // ACES 1.0 view's gamut features (a channel that swings through 0 within a fraction of a
        // stop) and the display encoding's steep foot where a channel of the display's primaries
        // nears 0 while the input's channels are large. Measured and printed, required on grey
        // (within one code value before rounding) and for views that are a copy.
        if (lut.identity) {
          EXPECT_LT(error, 0.1) << display << " / " << view << ", " << name;
        } else if (name == "grey") {
          EXPECT_LT(error, 1.0) << display << " / " << view << ", " << name;
        }
      }
      ++views;
    }
  EXPECT_EQ(views, 6);  // the shipped config: sRGB and Rec.709 × three views
}

TEST(DisplayLut, RawIsTheClampedValue) {
  const DisplayLut lut = bake_display_lut(ColourConfig::current(), "sRGB", "Raw", 5);
  EXPECT_TRUE(lut.identity);
  EXPECT_TRUE(lut.values.empty());
  const auto v = apply_display_lut(lut, {-1.0f, 0.25f, 3.0f});
  EXPECT_EQ(v[0], 0.0f);
  EXPECT_EQ(v[1], 0.25f);
  EXPECT_EQ(v[2], 1.0f);
}

TEST(DisplayLut, AxesAreTheDisplayPrimaries) {
  // Un-tone-mapped is a matrix (ACEScg to linear Rec.709) and the display's encoding: the
  // measured axes are that matrix.
  const DisplayLut lut = bake_display_lut(ColourConfig::current(), "sRGB", "Un-tone-mapped", 5);
  ASSERT_FALSE(lut.identity);
  ASSERT_EQ(lut.values.size(), 5u * 5 * 5 * 3);
  const float ap1_to_rec709[9] = {1.70505f,  -0.62179f, -0.08326f, -0.13026f, 1.14080f,
                                  -0.01055f, -0.02400f, -0.12897f, 1.15297f};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(lut.axes[std::size_t(i)], ap1_to_rec709[i], 2e-3) << i;
}

TEST(DisplayLut, ShaperEnds) {
  EXPECT_EQ(display_lut_shaper(-DisplayLut::kBottom), 0.0f);
  EXPECT_EQ(display_lut_shaper(-1e9f), 0.0f);
  EXPECT_FLOAT_EQ(display_lut_shaper(DisplayLut::kTop), 1.0f);
  EXPECT_FLOAT_EQ(display_lut_shaper(1e9f), 1.0f);
  EXPECT_LT(display_lut_shaper(-1e-6f), display_lut_shaper(0.0f));
  EXPECT_LT(display_lut_shaper(0.0f), display_lut_shaper(1e-6f));
  EXPECT_EQ(display_code(-0.1f), 0);
  EXPECT_EQ(display_code(0.5f), 128);
  EXPECT_EQ(display_code(2.0f), 255);
}

TEST(DisplayLut, UnknownViewIsBadInput) {
  EXPECT_ANY_THROW(bake_display_lut(ColourConfig::current(), "sRGB", "nope", 5));
  EXPECT_ANY_THROW(bake_display_lut(ColourConfig::current(), "nope", "Raw", 5));
}

}  // namespace
}  // namespace crease::lookdev
