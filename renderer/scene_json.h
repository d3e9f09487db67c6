// SPDX-License-Identifier: Apache-2.0
#pragma once

// The pieces of SCENE.json (docs/formats/scene.md) that LOOKDEV.json reuses: each reads one JSON
// value with SCENE.json's keys, types, ranges and checks, and throws BadInput naming the file and
// the JSON path (JsonValue::fail) as read_scene_file does.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/json_file.h"
#include "renderer/scene.h"

namespace crease::renderer::scene_json {

/// Resolves the file names of one JSON file: relative to its folder, frame tokens replaced by
/// `frame` when there is one, and each recorded in `inputs` (the files a run reads).
struct Reader {
  std::filesystem::path folder;
  std::optional<int> frame;
  std::vector<std::filesystem::path>* inputs;

  std::filesystem::path file(const JsonValue& value) const;
};

/// A number in [lo, hi]; `what` says what is expected.
double number_in(const JsonValue& value, double lo, double hi, const char* what);
/// A whole number in [lo, hi].
int whole_number(const JsonValue& value, int lo, int hi);
/// Three numbers, each within a float's range.
Eigen::Vector3d vector3(const JsonValue& value);
/// Three numbers of non-zero length, normalised.
Eigen::Vector3d direction(const JsonValue& value);

/// An image as a 4-channel texture (RGB, A = validity, 1 without alpha; a grey file's one
/// channel copied to RGB); a colour map is converted to the working space (ACEScg) from the
/// colour space the file declares (8/16-bit untagged files: sRGB - Texture). Throws as
/// read_image does.
TextureMap read_texture(const std::filesystem::path& path, bool colour_map);

/// "camera": {"eye", "target", "up", "fov_deg", "width", "height"} or {"capture": F}.
Camera read_scene_camera(const JsonValue& value, const Reader& reader);

/// The numbers of a material (albedo, roughness, specular, mean_free_path) that `value` has,
/// onto `m`: SCENE.json's materials and LOOKDEV.json's overrides share them.
void read_material_parameters(const JsonValue& value, Material& m);

/// {"file", "strength", "mode"} onto `d`; without "file" (allowed when `file_required` is false)
/// the map `d` has is kept, and there must be one.
void read_detail(const JsonValue& detail, DetailMap& d, const Reader& reader, bool file_required);

/// "materials": {name: material}, in the object's order.
std::vector<Material> read_materials(const JsonValue& value, const Reader& reader);

/// What may replace a mesh's "obj" and "subdiv" (a LOOKDEV.json variant's entry for the mesh):
/// the values and the reader of the file they are in. Empty: the scene's own.
struct MeshOverrides {
  std::optional<JsonValue> obj, subdiv;
  const Reader* reader = nullptr;  ///< resolves `obj`
};

/// One of "meshes": {"obj", "material", "transform", "subdiv"}, its material looked up by name
/// in `materials` and checked to have the UVs its maps need, `camera` choosing an "edge_px"
/// subdivision's level; `overrides` replace "obj" and "subdiv".
SceneMesh read_mesh(const JsonValue& value, const Reader& reader,
                    const std::vector<Material>& materials, const Camera& camera,
                    const MeshOverrides& overrides = {});

/// A light object of "lights"; `index` names it ("light<index>") when it has no "name".
Light read_light(const JsonValue& value, std::size_t index, const Reader& reader);
/// A non-empty array of lights with unique names and at most one environment.
std::vector<Light> read_lights(const JsonValue& array, const Reader& reader);

/// A name that names output files: 1 to 64 of [A-Za-z0-9_.-], not starting with '.'.
std::string file_name_part(const JsonValue& value);

}  // namespace crease::renderer::scene_json
