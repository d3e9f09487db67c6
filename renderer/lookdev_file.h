// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "renderer/scene_file.h"

namespace crease::renderer {

/// One look: the scene's materials with this variant's overrides applied (same order, same
/// indices as the scene's, so the scene's meshes refer to them unchanged).
struct LookdevVariant {
  std::string name;
  std::vector<Material> materials;
};

/// One lighting condition of the rig: the lights that replace the scene's own.
struct LookdevLighting {
  std::string name;
  std::vector<Light> lights;
};

/// A lookdev set-up as read from LOOKDEV.json.
struct LookdevFile {
  SceneFile scene;  ///< the scene it names; scene.scene.lights are not used (the rig replaces them)
  std::vector<LookdevVariant> variants;       ///< ≥ 1, names unique
  std::vector<LookdevLighting> rig;           ///< ≥ 1, names unique
  std::optional<int> reference;               ///< index into variants
  std::vector<std::filesystem::path> inputs;  ///< LOOKDEV.json, the scene's inputs, detail maps
};

/// Reads LOOKDEV.json (docs/formats/lookdev.md):
///
///     {"scene": "scene.json",                               (a SCENE.json, relative to this file)
///      "variants": [{"name": "base"},
///                   {"name": "wrinkles",
///                    "materials": {"skin": {"albedo": [r,g,b], "roughness": r, "specular": s,
///                                           "mean_free_path": d or [r,g,b],
///                                           "detail": {"file": F, "strength": s,
///                                                      "mode": "add"|"rnm"} or null}}}],
///      "lights": [{"name": "key_fill", "lights": [light objects as in SCENE.json]}],
///      "reference": "base"}                                 (optional)
///
/// Overrides take SCENE.json's keys, ranges and checks for the material's type (the skin-only keys
/// are errors on a lambert material). "detail" replaces the material's detail map; without "file"
/// it changes the strength or mode of the map the material has; null removes it. Variants change
/// materials only, never meshes or subdivision: the geometry is built once for every render.
/// Names (of variants and rig entries) are 1 to 64 characters of letters, digits, '_', '-' and
/// '.', not starting with '.': they name output files.
///
/// Throws BadInput naming the file and the JSON path ("look.json: variants[1].materials.skin:
/// ...") as read_scene_file does, and (with the scene file's own messages) for any problem of the
/// scene; for a repeated or bad name, a material override naming no material of the scene, a
/// detail map on a material of a mesh without UVs, a detail strength or mode with no map to change,
/// a rig entry without lights or whose lights SCENE.json would refuse (repeated names, two
/// environments) or whose light names clash with the scene's "aovs", and a reference naming no
/// variant.
LookdevFile read_lookdev_file(const std::filesystem::path& path);

}  // namespace crease::renderer
