// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/contact_sheet.h"

#include <algorithm>

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/image/bitmap_text.h"
#include "nodes/image/parallel.h"

namespace crease {
namespace {

int floor_half(int v) {
  return v >= 0 ? v / 2 : -((1 - v) / 2);
}

}  // namespace

ContactSheetLayout contact_sheet_layout(int count, int width, int height,
                                        const ContactSheetOptions& options) {
  if (options.columns < 1 || options.gap < 0)
    throw_processing("contact sheet: fewer than one column, or a negative gap");
  ContactSheetLayout layout;
  layout.rows = (count + options.columns - 1) / options.columns;
  if (options.column_labels.size() > std::size_t(options.columns) ||
      options.row_labels.size() > std::size_t(std::max(layout.rows, 0)))
    throw_processing(fmt::format(
        "contact sheet: {} column and {} row labels for {} columns and {} rows",
        options.column_labels.size(), options.row_labels.size(), options.columns, layout.rows));
  const int th = text_height(options.label_scale);
  if (!options.column_labels.empty()) layout.column_header_height = th + options.gap;
  if (!options.row_labels.empty()) {
    int widest = 0;
    for (const std::string& label : options.row_labels)
      widest = std::max(widest, text_width(label, options.label_scale));
    if (options.row_label_width > 0) widest = std::min(widest, options.row_label_width);
    layout.row_header_width = widest + options.gap;
  }
  layout.bounds = Rect::from_size(
      layout.row_header_width + options.gap + options.columns * (width + options.gap),
      layout.column_header_height + options.gap + layout.rows * (height + options.gap));
  return layout;
}

Rect contact_sheet_bounds(int count, int width, int height, const ContactSheetOptions& options) {
  return contact_sheet_layout(count, width, height, options).bounds;
}

void contact_sheet(const ImageView& dst, const std::vector<ConstImageView>& tiles,
                   const Rect& region, const ContactSheetOptions& options) {
  if (tiles.empty() || options.columns < 1 || options.gap < 0)
    throw_processing("contact sheet: no tiles, or fewer than one column");
  const Rect& first = tiles.front().bounds();
  for (const ConstImageView& t : tiles)
    if (t.bounds().width() != first.width() || t.bounds().height() != first.height() ||
        t.channels() < 3)
      throw_processing(
          fmt::format("contact sheet: every tile must be {}x{} with 3 or more channels",
                      first.width(), first.height()));
  const ContactSheetLayout layout =
      contact_sheet_layout(int(tiles.size()), first.width(), first.height(), options);
  const int left = layout.row_header_width, top = layout.column_header_height;
  const int cell_w = first.width() + options.gap, cell_h = first.height() + options.gap;
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        float* out = dst.pixel(x, y);
        const int sx = x - left, sy = y - top;  // in the sheet without its label strips
        const int col = (sx - options.gap) / cell_w, row = (sy - options.gap) / cell_h;
        const int tx = (sx - options.gap) % cell_w, ty = (sy - options.gap) % cell_h;
        const std::size_t k = std::size_t(row) * std::size_t(options.columns) + std::size_t(col);
        const bool inside = sx >= options.gap && sy >= options.gap && col < options.columns &&
                            tx < first.width() && ty < first.height() && k < tiles.size();
        const float* in = inside
                              ? tiles[k].pixel(tiles[k].bounds().x0 + tx, tiles[k].bounds().y0 + ty)
                              : options.background.data();
        for (int c = 0; c < 3; ++c) out[c] = in[c];
      }
  });

  // The labels, on the background of their strips, each cut to its own box.
  TextStyle style;
  style.scale = options.label_scale;
  style.colour = options.label_colour;
  const int th = text_height(options.label_scale);
  for (std::size_t j = 0; j < options.column_labels.size(); ++j) {
    const std::string label = fit_text(options.column_labels[j], first.width(), style.scale);
    const int x0 = left + options.gap + int(j) * cell_w;
    const Rect box{x0, options.gap, x0 + first.width(), options.gap + th};
    draw_text(dst, intersect(region, box),
              x0 + floor_half(first.width() - text_width(label, style.scale)), options.gap, label,
              style);
  }
  for (std::size_t i = 0; i < options.row_labels.size(); ++i) {
    const std::string label =
        fit_text(options.row_labels[i], layout.row_header_width - options.gap, style.scale);
    const int y0 = top + options.gap + int(i) * cell_h;
    const Rect box{options.gap, y0, layout.row_header_width, y0 + first.height()};
    draw_text(dst, intersect(region, box), options.gap, y0 + floor_half(first.height() - th), label,
              style);
  }
}

}  // namespace crease
