// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "renderer/scene_file.h"

namespace crease::renderer {

/// One camera the set-up is seen through.
struct LookdevCamera {
  std::string name;
  Camera camera;
};

/// One set of meshes the variants render: the scene's own (geometry 0), or the scene's with a
/// variant's mesh or subdivision overrides. Variants with the same overrides share one.
struct LookdevGeometry {
  std::vector<SceneMesh> meshes;  ///< the scene's meshes, in its order, overrides applied
  std::string description;        ///< "the scene's meshes", or what the overrides are
};

/// One look: the scene's materials with this variant's overrides applied (same order, same
/// indices as the scene's, so the meshes refer to them unchanged), on one of the geometries.
struct LookdevVariant {
  std::string name;
  std::vector<Material> materials;
  int geometry = 0;  ///< index into LookdevFile::geometries
};

/// One lighting condition: the lights that replace the scene's own. A sweep's steps are
/// conditions of their own, named SWEEP.NN, in order.
struct LookdevLighting {
  std::string name;
  std::vector<Light> lights;
  std::string sweep;  ///< the rig entry this is a step of; empty for a plain entry
  int step = 0;       ///< its step within the sweep, 0-based
};

/// A reference given as images: one per (camera, lighting condition).
struct LookdevReferenceImages {
  /// The file name with "{camera}" and "{lights}" in it, relative names resolved against
  /// LOOKDEV.json's folder.
  std::string pattern;
  /// pattern with `camera` and `lighting` put in.
  std::filesystem::path file(const std::string& camera, const std::string& lighting) const;
};

/// A lookdev set-up as read from LOOKDEV.json.
struct LookdevFile {
  std::filesystem::path path, scene_path;  ///< LOOKDEV.json and the SCENE.json it names
  SceneFile scene;  ///< the scene it names; scene.scene.lights are not used (the rig replaces them)
  std::vector<LookdevCamera> cameras;       ///< ≥ 1, names unique, every one of the same size
  std::vector<LookdevGeometry> geometries;  ///< ≥ 1; [0] is the scene's meshes
  std::vector<LookdevVariant> variants;     ///< ≥ 1, names unique
  std::vector<LookdevLighting> rig;         ///< ≥ 1, names unique, sweeps expanded into steps
  std::optional<int> reference;             ///< a variant (index into variants) …
  std::optional<LookdevReferenceImages> reference_images;  ///< … or images; at most one of the two
  std::vector<std::filesystem::path> inputs;  ///< LOOKDEV.json, the scene's inputs, maps, meshes
};

/// Reads LOOKDEV.json (docs/formats/lookdev.md):
///
///     {"scene": "scene.json",                               (a SCENE.json, relative to this file)
///      "cameras": [{"name": "front", "camera": {camera as in SCENE.json}}],       (optional)
///      "variants": [{"name": "base"},
///                   {"name": "wrinkles",
///                    "materials": {"skin": {"albedo": [r,g,b], "roughness": r, "specular": s,
///                                           "mean_free_path": d or [r,g,b],
///                                           "detail": {"file": F, "strength": s,
///                                                      "mode": "add"|"rnm"} or null}},
///                    "meshes": [{"obj": F, "subdiv": {as in SCENE.json}}]}],  (one per mesh)
///      "lights": [{"name": "key_fill", "lights": [light objects as in SCENE.json]},
///                 {"name": "orbit", "lights": [...],
///                  "sweep": {"light": "key", "steps": 12, "degrees": 360, "axis": [0, 1, 0],
///                            "pivot": [x, y, z]}}],
///      "reference": "base" or {"images": "ref/{camera}/{lights}.exr"}}       (optional)
///
/// Overrides take SCENE.json's keys, ranges and checks for the material's type (the skin-only keys
/// are errors on a lambert material). "detail" replaces the material's detail map; without "file"
/// it changes the strength or mode of the map the material has; null removes it. A variant's
/// "meshes" has one object per scene mesh, each replacing that mesh's "obj" and/or "subdiv" (an
/// empty object keeps the scene's). A sweep turns its named light by `degrees` · k / `steps`
/// about `axis` through `pivot` (default: the centre of the scene meshes' bounding box) for step
/// k = 0 … steps − 1: a directional light's direction, a sphere's centre, a rect's centre and
/// edges, an environment's map (about the axis through the origin). Names (of cameras, variants
/// and rig entries) are 1 to 64 characters of letters, digits, '_', '-' and '.', not starting
/// with '.': they name output files.
///
/// Throws BadInput naming the file and the JSON path ("look.json: variants[1].materials.skin:
/// ...") as read_scene_file does, and (with the scene file's own messages) for any problem of the
/// scene; for a repeated or bad name (a sweep's steps' names included), cameras of different
/// sizes, a material override naming no material of the scene, a detail map on a material of a
/// mesh without UVs, a detail strength or mode with no map to change, a "meshes" override of
/// another length than the scene's meshes, a rig entry without lights or whose lights SCENE.json
/// would refuse (repeated names, two environments) or whose light names clash with the scene's
/// "aovs", a sweep naming no light of its entry or with fewer than 2 or more than 360 steps, a
/// reference naming no variant, and a reference pattern without "{lights}" (or without
/// "{camera}" when there are several cameras).
LookdevFile read_lookdev_file(const std::filesystem::path& path);

}  // namespace crease::renderer
