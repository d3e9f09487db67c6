// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <vector>

#include "nodes/image/image_view.h"

namespace crease {

struct ContactSheetOptions {
  int columns = 1;
  int gap = 4;  ///< pixels between tiles and around the sheet
  std::array<float, 3> background{0.02f, 0.02f, 0.02f};
};

/// The bounds of a sheet of `count` tiles of width × height pixels in `options.columns` columns:
/// from (0, 0), the tiles with `gap` pixels between and around them.
Rect contact_sheet_bounds(int count, int width, int height, const ContactSheetOptions& options);

/// A contact sheet over `region`: tile k (row by row: row k / columns, column k % columns) is
/// `tiles[k]`'s first three channels, placed with its top-left corner at
/// (gap + column (width + gap), gap + row (height + gap)) whatever its own origin; everything
/// else is the background. Every tile must have the first tile's size and ≥ 3 channels; `dst`
/// has ≥ 3 channels (three written). Per pixel, so any region split gives the same result.
void contact_sheet(const ImageView& dst, const std::vector<ConstImageView>& tiles,
                   const Rect& region, const ContactSheetOptions& options);

}  // namespace crease
