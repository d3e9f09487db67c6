// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/contact_sheet.h"

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/image/parallel.h"

namespace crease {

Rect contact_sheet_bounds(int count, int width, int height, const ContactSheetOptions& options) {
  const int rows = (count + options.columns - 1) / options.columns;
  return Rect::from_size(options.gap + options.columns * (width + options.gap),
                         options.gap + rows * (height + options.gap));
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
  const int cell_w = first.width() + options.gap, cell_h = first.height() + options.gap;
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        float* out = dst.pixel(x, y);
        const int col = (x - options.gap) / cell_w, row = (y - options.gap) / cell_h;
        const int tx = (x - options.gap) % cell_w, ty = (y - options.gap) % cell_h;
        const std::size_t k = std::size_t(row) * std::size_t(options.columns) + std::size_t(col);
        const bool inside = x >= options.gap && y >= options.gap && col < options.columns &&
                            tx < first.width() && ty < first.height() && k < tiles.size();
        const float* in = inside
                              ? tiles[k].pixel(tiles[k].bounds().x0 + tx, tiles[k].bounds().y0 + ty)
                              : options.background.data();
        for (int c = 0; c < 3; ++c) out[c] = in[c];
      }
  });
}

}  // namespace crease
