// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "renderer/scene.h"

namespace crease::renderer {

/// A scene as read from SCENE.json, with the files it names (the output must be none of them).
struct SceneFile {
  Scene scene;
  std::vector<std::filesystem::path> inputs;  ///< the JSON itself, meshes, cameras, maps
  /// The AOVs to write (AovLayout's names): the scene's "aovs", else AovLayout::default_names().
  std::vector<std::string> aovs;
};

/// Reads SCENE.json (docs/formats/scene.md for every key, its type, default and range):
///
///     {"camera": {"eye": [x,y,z], "target": [x,y,z], "up": [x,y,z], "fov_deg": F,
///                 "width": W, "height": H}            (fov_deg: the horizontal field of view)
///        or {"capture": "cam.json"}                   (a camera JSON, io/camera_file.h),
///      "meshes": [{"obj": "face.obj", "material": "skin",
///                  "transform": [[4 numbers] x 4]     (optional, row-major, affine, mesh to
///                  world), "subdiv": {"scheme": "catmark"|"loop"|"none", "level": L
///                             or "edge_px": E (the level for which the mesh's edges in view
///                             project to at most E pixels of the camera: subdivision_level.h),
///                             "creases": [{"edge": [i, j], "sharpness": s}, ...]}}],
///      "materials": {"skin": {"type": "lambert"|"skin", "albedo": [r,g,b], "roughness": r,
///                    "specular": s, "mean_free_path": d or [r, g, b],
///                    "maps": {"albedo": F, "specular": F, "roughness": F, "normal": F,
///                             "detail": {"file": F, "strength": s, "mode": "add"|"rnm"}}}},
///      "lights": [{"type": "directional", "direction": [x,y,z], "irradiance": [r,g,b]},
///                 {"type": "sphere", "center": [x,y,z], "radius": r, "radiance": [r,g,b]},
///                 {"type": "rect", "center": [x,y,z], "edge_u": [x,y,z], "edge_v": [x,y,z],
///                  "radiance": [r,g,b]},
///                 {"type": "environment", "color": [r,g,b]} or {..., "map": "sky.exr"}],
///                 (each may have a "name", which names its AOV)
///      "samples": N, "max_depth": D,
///      "aovs": ["albedo", "N", "Z", "diffuse", "specular", "lights"]}  (optional: the AOVs
///                 written besides the beauty, renderer/aov.h; the default is all but lights)
///
/// File names are relative to the JSON's folder; with `frame`, frame tokens in them
/// (io/frame_set.h) are replaced by it. Colour maps (albedo, environment) are converted from the
/// colour space they declare to ACEScg; data maps are read as stored.
///
/// Throws BadInput naming the file and the JSON path ("scene.json: lights[1].type: ...") for an
/// unknown key or type, a missing mesh, camera or map (with the reader's own message), a bad
/// number (not finite, beyond a float's range, out of range, a negative colour, an albedo
/// above 1, a direction of length 0), a mesh without UVs whose material has maps, a Loop mesh
/// with non-triangles, a crease on an edge the mesh lacks, a catmark or loop subdivision with
/// both or neither of level and edge_px (scheme none ignores them), and an environment map that is
/// not 2:1 or has a pixel that is not finite.
SceneFile read_scene_file(const std::filesystem::path& path, std::optional<int> frame = {});

/// The same scene already parsed (a Python dict, say): `source` names it in messages in the
/// file's place, and file names in it are relative to `folder`. `inputs` lists the files it
/// names.
SceneFile read_scene_json(const nlohmann::json& document, const std::filesystem::path& source,
                          const std::filesystem::path& folder, std::optional<int> frame = {});

}  // namespace crease::renderer
