// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "renderer/lookdev_file.h"

namespace crease::lookdev {

struct LookdevOptions {
  int samples = 0;       ///< per pixel; 0: the scene's "samples"
  bool preview = false;  ///< one direct-lighting pass (RenderOptions::preview)
  std::string command;   ///< the command line, stamped into every file and metrics.json
  /// Not empty: render nothing, but take each cell's render from this lookdev graph's frames
  /// (lookdev/graph.h: frame lookdev_frame()'s EXR, as `crease run GRAPH.json` wrote it); a
  /// frame that is missing or unreadable is a failed render.
  std::filesystem::path renders_from_graph;
};

/// What a run did: every render (camera, lighting condition, variant) and how many failed, and
/// why metrics were left out (a missing reference image, a failed reference render).
struct LookdevSummary {
  int renders = 0, failed = 0;
  std::vector<std::string> notes;
};

/// The number of steps run_lookdev() reports through `step`.
int lookdev_steps(const renderer::LookdevFile& file, const LookdevOptions& options);

/// Renders every (camera, lighting condition, variant) of `file`, each variant on its geometry
/// (LookdevFile::geometries, each built once and shared by every render that uses it), each with
/// RenderOptions{frame 0, options.samples, options.preview} so that it equals `crease render` of
/// the scene with that camera, that variant's materials and meshes and that condition's lights;
/// then writes into `dir`, all at once through an AtomicDirectory whose stamp is index.html
/// (docs/formats/lookdev.md): each render (paths::render), the labelled contact sheet (rows:
/// camera and lighting condition, columns: variants) as paths::kSheet and paths::kSheetPng; with
/// a reference (a variant, or images per camera and condition) the differences
/// (paths::difference) and paths::kMetrics; and the report, index.html (lookdev/report.h).
///
/// With options.renders_from_graph, the renders are read from the graph's frames (and copied into
/// `dir`) instead of rendered: the report assembled after a farm rendered the graph.
///
/// A render that throws is recorded as failed (its cell in the report shows the error, the sheet's
/// tile is black, metrics.json lists it as failed) and the others go on; the folder is written
/// all the same and the summary counts the failures. A missing reference image, or a failed
/// reference render, leaves that camera and condition without metrics, with a note.
/// Each beauty is held in memory until the sheet, metrics and report are made. `step` is called
/// once per step (lookdev_steps()) with what was done. Throws BadInput when `dir` cannot be
/// written (AtomicDirectory's checks) or a reference image is not the cameras' size, both before
/// any rendering, and as the writers do; nothing is left in `dir` then.
LookdevSummary run_lookdev(const renderer::LookdevFile& file, const std::filesystem::path& dir,
                           const LookdevOptions& options,
                           const std::function<void(const std::string&)>& step);

}  // namespace crease::lookdev
