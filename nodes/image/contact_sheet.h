// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <string>
#include <vector>

#include "nodes/image/image_view.h"

namespace crease {

struct ContactSheetOptions {
  int columns = 1;
  int gap = 4;  ///< pixels between tiles and around the sheet
  std::array<float, 3> background{0.02f, 0.02f, 0.02f};

  /// Labels (UTF-8, drawn with nodes/image/bitmap_text.h), at most one per column and one per
  /// row; columns or rows past the end of a list are left unlabelled. No column labels: no
  /// column-header strip; no row labels: no row-header strip (the sheet is then exactly as
  /// without labels).
  std::vector<std::string> column_labels, row_labels;
  int label_scale = 2;  ///< image pixels per font pixel, 1 to 64
  std::array<float, 3> label_colour{0.8f, 0.8f, 0.8f};
  /// The widest the row-header strip's labels may be, in pixels; 0: as wide as the widest label.
  int row_label_width = 0;
};

/// Where a contact sheet puts things, for `count` tiles of width × height pixels. With
/// H = column_header_height, W = row_header_width, th = text_height(label_scale):
/// - H = th + gap with column labels, else 0; W = (the widest row label's text_width, at most
///   row_label_width when that is > 0) + gap with row labels, else 0.
/// - Tile k (row k / columns, column k % columns) has its top-left corner at
///   (W + gap + column (width + gap), H + gap + row (height + gap)).
/// - bounds, from (0, 0): W + gap + columns (width + gap) wide, H + gap + rows (height + gap) high.
/// - Column label j is fit_text(label, width, label_scale), centred over column j: its left edge
///   at the tile's left + (width − its text_width) / 2 (rounded down), its top at y = gap; it is
///   cut to the box [tile's left, tile's right) × [gap, gap + th).
/// - Row label i is fit_text(label, W − gap, label_scale), left-aligned at x = gap and centred on
///   row i: its top at the row's top + (height − th) / 2 (rounded down); it is cut to the box
///   [gap, W) × [row's top, row's top + height).
struct ContactSheetLayout {
  Rect bounds;                   ///< the whole sheet, from (0, 0)
  int column_header_height = 0;  ///< H, pixels
  int row_header_width = 0;      ///< W, pixels
  int rows = 0;                  ///< rows of tiles: count / columns, rounded up
};

/// The layout above. Throws Error (Processing) for fewer than one column, a negative gap, a label
/// scale outside 1–64, or more column (row) labels than columns (rows).
ContactSheetLayout contact_sheet_layout(int count, int width, int height,
                                        const ContactSheetOptions& options);

/// The bounds of a sheet of `count` tiles of width × height pixels in `options.columns` columns:
/// from (0, 0), the tiles with `gap` pixels between and around them, and the label strips
/// (contact_sheet_layout(...).bounds).
Rect contact_sheet_bounds(int count, int width, int height, const ContactSheetOptions& options);

/// A contact sheet over `region`: tile k (row by row: row k / columns, column k % columns) is
/// `tiles[k]`'s first three channels, placed with its top-left corner where
/// `contact_sheet_layout` says, whatever its own origin; the labels are drawn in `label_colour`
/// where it says; everything else is the background. Every tile must have the first tile's size
/// and ≥ 3 channels; `dst` has ≥ 3 channels (three written). Per pixel, so any region split gives
/// the same result. Throws Error (Processing) for the cases above and contact_sheet_layout's.
void contact_sheet(const ImageView& dst, const std::vector<ConstImageView>& tiles,
                   const Rect& region, const ContactSheetOptions& options);

}  // namespace crease
