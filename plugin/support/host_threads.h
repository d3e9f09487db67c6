// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>

#include "nodes/image/rect.h"

namespace crease::ofx {

/// Runs `fn(band)` over disjoint bands of `region`'s rows on the host's threads (the
/// multithread suite), so a render uses the threads the host budgets for it: each band runs its
/// node calls in a one-thread TBB arena, so nodes/'s own parallel loops stay on that thread.
/// Without the suite (or with one CPU) it is one call on the calling thread, and the nodes use
/// TBB as in the CLI. Node results are per-row deterministic, so the bands change no bit. The
/// first exception a band throws is rethrown here once every band has finished.
void for_each_band(const Rect& region, const std::function<void(const Rect& band)>& fn);

}  // namespace crease::ofx
