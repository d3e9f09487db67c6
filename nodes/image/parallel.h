// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "nodes/image/rect.h"

namespace crease {

/// Calls `rows(y_begin, y_end)` on disjoint bands of `region`'s rows, in parallel (TBB).
///
/// Operations written on it compute each output row from its inputs alone, so the result is the
/// same bits whatever the number of threads or the way TBB splits the band: determinism comes from
/// the per-row independence, not from the schedule.
///
/// `grain_rows`: bands are split no finer than this (TBB's grain size, so a band has at least half
/// as many rows): for operations with a per-band cost, such as rows read above and below it.
template <class RowsFn>
void parallel_rows(const Rect& region, RowsFn&& rows, int grain_rows = 1) {
  if (region.empty()) return;
  tbb::parallel_for(tbb::blocked_range<int>(region.y0, region.y1, std::size_t(grain_rows)),
                    [&](const tbb::blocked_range<int>& band) { rows(band.begin(), band.end()); });
}

}  // namespace crease
