// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/image_view.h"

#include <fmt/format.h>

namespace crease {

void require_covers(const ConstImageView& view, const Rect& region, const char* operation,
                    const char* role) {
  if (!view.bounds().contains(region)) {
    const Rect& b = view.bounds();
    throw_processing(fmt::format(
        "{}: the {} image [{},{})x[{},{}) does not cover the region "
        "[{},{})x[{},{})",
        operation, role, b.x0, b.x1, b.y0, b.y1, region.x0, region.x1, region.y0, region.y1));
  }
}

}  // namespace crease
