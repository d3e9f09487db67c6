// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <nlohmann/json.hpp>

#include "io/atomic_output.h"
#include "nodes/capture/triangulation.h"

namespace crease {

/// Writes the REPORT.json of `crease triangulate --report` through `out` and commits it:
///
///   {"rms_px": R, "max_px": M,
///    "markers": [{"name": "brow_l", "position": [x, y, z],
///                 "error_px": {"left": e, "right": e, "rms": e}, "dlt_rms_px": e}, ...],
///    "left_only": [names], "right_only": [names],
///    "rejected": [{"name": "chin", "reason": "behind the right camera (depth -12.5)"}, ...]}
///
/// Positions in world units; errors are reprojection errors in pixels, after refinement
/// (dlt_rms_px: of the linear solution it started from). rms_px is the RMS over every
/// triangulated marker and both views, max_px the largest single-view error (0 with no markers).
/// Numbers are written so that they read back to the same doubles.
void write_triangulation_report(AtomicOutput& out, const StereoTriangulation& result);

/// The report's contents, as write_triangulation_report writes them.
nlohmann::ordered_json triangulation_report(const StereoTriangulation& result);

}  // namespace crease
