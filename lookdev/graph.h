// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "renderer/lookdev_file.h"

namespace crease::lookdev {

/// Where a lookdev graph keeps its frames: `GRAPH.json`'s folder / `STEM.frames/`, holding frame
/// k's SCENE.json (`NNNN.json`) and render (`NNNN.exr`), k = 1 … cells, four digits.
struct LookdevGraphPaths {
  explicit LookdevGraphPaths(const std::filesystem::path& graph);
  std::filesystem::path graph, frames;
  std::filesystem::path scene(int frame) const;   ///< frame's SCENE.json
  std::filesystem::path render(int frame) const;  ///< frame's EXR, once `crease run` made it
};

/// The frame that renders cell (camera, lighting, variant): 1 + its index in the run's order
/// (camera, then lighting condition, then variant).
int lookdev_frame(const renderer::LookdevFile& file, int camera, int lighting, int variant);

/// The SCENE.json that renders one cell: the scene's camera, meshes, materials, samples,
/// max_depth and aovs with LOOKDEV.json's choices for that cell put in (its camera, the
/// variant's material and mesh overrides, the condition's lights, a sweep's light turned), every
/// file name absolute. `look` and `scene` are the JSON of file.path and file.scene_path (which
/// LookdevFile no longer holds; read once for every cell). Rendered by `crease render` (frame 0's
/// random numbers), it gives the cell's render of run_lookdev() to float rounding of the turned
/// light.
nlohmann::ordered_json lookdev_cell_scene(const renderer::LookdevFile& file,
                                          const nlohmann::json& look, const nlohmann::json& scene,
                                          int camera, int lighting, int variant);

/// Writes `paths.graph` (GRAPH.json, docs/formats/graph.md): one "render" step over frames 1 …
/// cells, reading `paths.scene(####)` and writing `paths.render(####)`, with `spp` (> 0) or
/// `preview` as its params; and every frame's SCENE.json. Each file is written atomically. A
/// frame whose SCENE.json is already there with the same text keeps its render; for any other the
/// render an earlier graph left (`paths.render(frame)`) is removed, so that `--report-only` never
/// takes it for this graph's. Returns the number of frames. Throws BadInput when a file cannot be
/// written.
int write_lookdev_graph(const renderer::LookdevFile& file, const LookdevGraphPaths& paths, int spp,
                        bool preview);

}  // namespace crease::lookdev
