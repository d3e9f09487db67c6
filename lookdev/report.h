// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "nodes/image/image.h"

namespace crease::lookdev {

/// One lighting condition as the report shows it: a row of the grid, or one step of a sweep
/// (a scrubber in the report walks a sweep's steps in order).
struct ReportLighting {
  std::string name;   ///< unique; names the row ("key_fill", "key_orbit.03")
  std::string sweep;  ///< the sweep it is a step of ("key_orbit"), empty for a plain condition
  int step = 0;       ///< its step within the sweep, 0-based
};

/// How one render measures against the reference render of the same camera and lighting.
struct ReportMetrics {
  double relative_rmse = 0;  ///< beauty RGB, scene-linear working space (ACEScg)
  double psnr_db = 0;        ///< display-referred, clamped to [0, 1], peak 1; +inf if identical
  double flip_mean = 0;      ///< mean LDR-ꟻLIP of the same display-referred images
};

/// One (camera, lighting, variant) render.
struct ReportCell {
  int camera = 0, lighting = 0, variant = 0;  ///< indices into ReportInput's lists
  std::string exr;                            ///< the render's EXR, relative to the report's folder
  /// The beauty, scene-linear working space (ACEScg), ≥ 3 channels with R, G, B first; empty
  /// (no channels) when the render failed.
  Image beauty;
  std::string error;                     ///< why the render failed; empty when it did not
  std::optional<ReportMetrics> metrics;  ///< against the reference; none for the reference itself
  /// Difference images against the reference, relative to the report's folder, by kind:
  /// "absolute", "relative" (EXR, scene-linear) and "flip" (PNG heat map, colour scale in it).
  std::map<std::string, std::string> differences;
};

/// Everything index.html shows.
struct ReportInput {
  std::string title;    ///< the page's heading (LOOKDEV.json's file name)
  std::string command;  ///< the command line that made the folder, shown verbatim
  std::vector<std::string> cameras, variants;
  std::vector<ReportLighting> lightings;
  std::optional<int> reference;   ///< a variant index, or none (no metrics, no differences)
  std::string reference_label;    ///< what the reference is ("variant base", "given EXRs")
  std::vector<ReportCell> cells;  ///< every (camera, lighting, variant), in that nesting order
};

/// Writes `dir`/index.html and the files it loads (under `dir`/report/): a page that works from
/// file:// with no network. It shows the grid (lightings × variants, one camera at a time),
/// compares any two cells by a draggable wipe, side by side or their difference, applies an
/// exposure in stops before the chosen display view of the colour configuration (each view the
/// steps of the OCIO processor that `crease convert --display D --view V` uses, colour_program(),
/// or where it has none a lattice baked from it), walks sweeps with a scrubber, and lists the
/// metrics in a sortable table. Failed cells are shown as failed, with their error. `dir` must
/// exist; the files are written directly (the caller makes the folder atomic). Throws BadInput when
/// a file cannot be written.
void write_report(const std::filesystem::path& dir, const ReportInput& input);

}  // namespace crease::lookdev
