// SPDX-License-Identifier: Apache-2.0
#include "renderer/lookdev_file.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "io/json_file.h"
#include "nodes/error.h"
#include "renderer/aov.h"
#include "renderer/scene_json.h"

namespace crease::renderer {
namespace fs = std::filesystem;
using namespace scene_json;

namespace {

constexpr int kMaxSweepSteps = 360;

/// Replaces every "{token}" in `text` by `value`.
std::string replace_all(std::string text, const std::string& token, const std::string& value) {
  for (std::size_t at = text.find(token); at != std::string::npos;
       at = text.find(token, at + value.size()))
    text.replace(at, token.size(), value);
  return text;
}

/// The variant's "materials" overrides onto `variant.materials`; maps need UVs on the variant's
/// meshes.
void read_material_overrides(const JsonValue& overrides, LookdevVariant& variant,
                             const std::vector<SceneMesh>& meshes, const Reader& reader) {
  if (!overrides.json().is_object())
    overrides.fail("expected an object of material names and their overrides");
  for (const auto& item : overrides.json().items()) {
    const std::string& name = item.key();
    const JsonValue o = overrides[name];
    auto it = std::find_if(variant.materials.begin(), variant.materials.end(),
                           [&](const Material& m) { return m.name == name; });
    if (it == variant.materials.end())
      o.fail(fmt::format("the scene has no material called \"{}\"", name));
    Material& m = *it;
    if (m.type == MaterialType::Lambert)
      o.require_object({"albedo", "detail"});  // the skin-only keys are errors here
    else
      o.require_object({"albedo", "roughness", "specular", "mean_free_path", "detail"});
    read_material_parameters(o, m);
    if (o.has("detail")) {
      if (o["detail"].json().is_null())
        m.detail = {};
      else
        read_detail(o["detail"], m.detail, reader, false);
    }
    const int index = int(it - variant.materials.begin());
    if (m.needs_uvs())
      for (const SceneMesh& mesh : meshes)
        if (mesh.material == index && !mesh.mesh.has_uvs())
          o.fail(
              fmt::format("{}: the mesh has no texture coordinates (vt), which material "
                          "\"{}\"'s maps need",
                          mesh.name, name));
  }
}

/// The centre of the meshes' bounding box: where a sweep turns lights around by default.
Eigen::Vector3f centre_of(const std::vector<SceneMesh>& meshes) {
  Eigen::AlignedBox3d box;
  for (const SceneMesh& m : meshes)
    for (const Eigen::Vector3d& p : m.mesh.positions) box.extend(p);
  return box.isEmpty() ? Eigen::Vector3f::Zero() : Eigen::Vector3f(box.center().cast<float>());
}

/// `light` turned by `rotation` about `pivot` (an environment about the origin: it is at
/// infinity, so only its orientation turns).
Light turned(Light light, const Eigen::Matrix3f& rotation, const Eigen::Vector3f& pivot) {
  switch (light.type) {
    case LightType::Directional:
      light.direction = (rotation * light.direction).normalized();
      break;
    case LightType::Sphere:
      light.centre = pivot + rotation * (light.centre - pivot);
      break;
    case LightType::Rect:
      light.centre = pivot + rotation * (light.centre - pivot);
      light.edge_u = rotation * light.edge_u;
      light.edge_v = rotation * light.edge_v;
      break;
    case LightType::Environment:
      light.orientation = rotation * light.orientation;
      break;
  }
  return light;
}

/// A rig entry with a "sweep": its steps, each a lighting condition.
std::vector<LookdevLighting> read_sweep(const JsonValue& sweep, const std::string& name,
                                        const std::vector<Light>& lights,
                                        const Eigen::Vector3f& default_pivot) {
  sweep.require_object({"light", "steps", "degrees", "axis", "pivot"});
  const std::string light = sweep["light"].string("a light's name (a string)");
  auto it =
      std::find_if(lights.begin(), lights.end(), [&](const Light& l) { return l.name == light; });
  if (it == lights.end())
    sweep["light"].fail(fmt::format("the entry has no light called \"{}\"", light));
  const int steps = whole_number(sweep["steps"], 2, kMaxSweepSteps);
  const double degrees =
      sweep.has("degrees") ? number_in(sweep["degrees"], -3600, 3600, "an angle in degrees") : 360;
  const Eigen::Vector3f axis = sweep.has("axis")
                                   ? Eigen::Vector3f(direction(sweep["axis"]).cast<float>())
                                   : Eigen::Vector3f::UnitY();
  const Eigen::Vector3f pivot =
      sweep.has("pivot") ? Eigen::Vector3f(vector3(sweep["pivot"]).cast<float>()) : default_pivot;
  const int digits = std::max(2, int(std::to_string(steps - 1).size()));
  std::vector<LookdevLighting> result;
  for (int k = 0; k < steps; ++k) {
    LookdevLighting step{fmt::format("{}.{:0{}}", name, k, digits), lights, name, k};
    if (step.name.size() > 64)
      sweep.fail(fmt::format("its steps' names (\"{}\") are longer than 64 characters", step.name));
    const double angle = degrees * k / steps * std::numbers::pi / 180;
    const Eigen::Matrix3f rotation = Eigen::AngleAxisf(float(angle), axis).toRotationMatrix();
    Light& l = step.lights[std::size_t(it - lights.begin())];
    l = turned(l, rotation, pivot);
    result.push_back(std::move(step));
  }
  return result;
}

}  // namespace

fs::path LookdevReferenceImages::file(const std::string& camera,
                                      const std::string& lighting) const {
  return replace_all(replace_all(pattern, "{camera}", camera), "{lights}", lighting);
}

LookdevFile read_lookdev_file(const fs::path& path) {
  LookdevFile result;
  result.inputs.push_back(path);
  const nlohmann::json document = read_json_file(path);
  const JsonValue root(path, document, "");
  root.require_object({"scene", "cameras", "variants", "lights", "reference"});
  const Reader reader{path.parent_path(), std::nullopt, &result.inputs};
  const fs::path scene_path = reader.file(root["scene"]);
  result.path = path;
  result.scene_path = scene_path;
  result.scene = root["scene"].reading([&] { return read_scene_file(scene_path); });
  result.inputs.insert(result.inputs.end(), result.scene.inputs.begin(), result.scene.inputs.end());
  const Scene& scene = result.scene.scene;

  if (root.has("cameras")) {
    const std::vector<JsonValue> cameras = root["cameras"].array();
    if (cameras.empty()) root["cameras"].fail("give at least one camera, or leave the key out");
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      cameras[i].require_object({"name", "camera"});
      LookdevCamera c{file_name_part(cameras[i]["name"]),
                      read_scene_camera(cameras[i]["camera"], reader)};
      for (std::size_t j = 0; j < i; ++j)
        if (result.cameras[j].name == c.name)
          cameras[i]["name"].fail(fmt::format("cameras[{}] has the same name, \"{}\"", j, c.name));
      const Camera& first = result.cameras.empty() ? c.camera : result.cameras.front().camera;
      if (c.camera.width != first.width || c.camera.height != first.height)
        cameras[i]["camera"].fail(fmt::format(
            "its image is {}x{} but cameras[0]'s is {}x{}: a contact sheet's tiles are one size",
            c.camera.width, c.camera.height, first.width, first.height));
      result.cameras.push_back(std::move(c));
    }
  } else {
    result.cameras.push_back({"camera", scene.camera});
  }

  // The scene's mesh objects, which a variant's "meshes" overrides are applied to.
  const nlohmann::json scene_document = read_json_file(scene_path);
  const JsonValue scene_root(scene_path, scene_document, "");
  const std::vector<JsonValue> scene_meshes = scene_root["meshes"].array();
  std::vector<fs::path> scene_inputs;  // already recorded in result.inputs by read_scene_file
  const Reader scene_reader{scene_path.parent_path(), std::nullopt, &scene_inputs};
  result.geometries.push_back({scene.meshes, "the scene's meshes"});
  std::map<std::string, int> geometry_of;  // the overrides' text → geometry index

  const std::vector<JsonValue> variants = root["variants"].array();
  if (variants.empty()) root["variants"].fail("give at least one variant");
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const JsonValue& v = variants[i];
    v.require_object({"name", "materials", "meshes"});
    LookdevVariant variant{file_name_part(v["name"]), scene.materials, 0};
    for (std::size_t j = 0; j < i; ++j)
      if (result.variants[j].name == variant.name)
        v["name"].fail(fmt::format("variants[{}] has the same name, \"{}\"", j, variant.name));
    if (v.has("meshes")) {
      const std::vector<JsonValue> overrides = v["meshes"].array();
      if (overrides.size() != scene_meshes.size())
        v["meshes"].fail(
            fmt::format("the scene has {} meshes; give one object for each", scene_meshes.size()));
      std::string key;
      for (std::size_t m = 0; m < overrides.size(); ++m) {
        overrides[m].require_object({"obj", "subdiv"});
        key += overrides[m].has("obj")
                   ? reader.file(overrides[m]["obj"]).lexically_normal().string()
                   : std::string();
        key +=
            '\n' + (overrides[m].has("subdiv") ? overrides[m]["subdiv"].json().dump() : "") + '\n';
      }
      auto [it, added] = geometry_of.try_emplace(key, int(result.geometries.size()));
      if (added) {
        LookdevGeometry geometry;
        for (std::size_t m = 0; m < overrides.size(); ++m) {
          MeshOverrides o;
          if (overrides[m].has("obj")) o.obj = overrides[m]["obj"];
          if (overrides[m].has("subdiv")) o.subdiv = overrides[m]["subdiv"];
          o.reader = &reader;
          geometry.meshes.push_back(
              read_mesh(scene_meshes[m], scene_reader, scene.materials, scene.camera, o));
        }
        geometry.description = fmt::format("variant {}'s meshes", variant.name);
        result.geometries.push_back(std::move(geometry));
      }
      variant.geometry = it->second;
    }
    if (v.has("materials"))
      read_material_overrides(v["materials"], variant,
                              result.geometries[std::size_t(variant.geometry)].meshes, reader);
    result.variants.push_back(std::move(variant));
  }

  const Eigen::Vector3f pivot = centre_of(scene.meshes);
  const std::vector<JsonValue> rig = root["lights"].array();
  if (rig.empty()) root["lights"].fail("give at least one lighting condition");
  for (std::size_t i = 0; i < rig.size(); ++i) {
    const JsonValue& r = rig[i];
    r.require_object({"name", "lights", "sweep"});
    const std::string name = file_name_part(r["name"]);
    const std::vector<Light> lights = read_lights(r["lights"], reader);
    try {
      (void)AovLayout(result.scene.aovs, lights);  // the scene's AOVs with these lights
    } catch (const Error& e) {
      r["lights"].fail(fmt::format("with the scene's AOVs: {}", e.what()));
    }
    std::vector<LookdevLighting> conditions =
        r.has("sweep") ? read_sweep(r["sweep"], name, lights, pivot)
                       : std::vector<LookdevLighting>{{name, lights, "", 0}};
    // Conditions, sweeps and steps share one namespace: they name rows, files and scrubbers.
    for (const LookdevLighting& c : conditions)
      for (const LookdevLighting& earlier : result.rig)
        if (earlier.name == c.name || earlier.name == c.sweep ||
            (!earlier.sweep.empty() && (earlier.sweep == c.name || earlier.sweep == c.sweep)))
          r["name"].fail(fmt::format("an earlier entry of \"lights\" uses the same name, \"{}\"",
                                     earlier.name == c.name ? c.name : earlier.sweep));
    result.rig.insert(result.rig.end(), conditions.begin(), conditions.end());
  }

  if (root.has("reference")) {
    const JsonValue ref = root["reference"];
    if (ref.json().is_object()) {
      ref.require_object({"images"});
      const std::string pattern = ref["images"].string("a file name pattern (a string)");
      if (pattern.find("{lights}") == std::string::npos)
        ref["images"].fail("the pattern needs \"{lights}\": one image per lighting condition");
      if (result.cameras.size() > 1 && pattern.find("{camera}") == std::string::npos)
        ref["images"].fail("the pattern needs \"{camera}\": there are several cameras");
      const fs::path p = pattern;
      result.reference_images =
          LookdevReferenceImages{(p.is_absolute() ? p : path.parent_path() / p).string()};
    } else {
      const std::string name = ref.string("a variant's name, or {\"images\": pattern}");
      auto it = std::find_if(result.variants.begin(), result.variants.end(),
                             [&](const LookdevVariant& v) { return v.name == name; });
      if (it == result.variants.end()) ref.fail(fmt::format("no variant is called \"{}\"", name));
      result.reference = int(it - result.variants.begin());
    }
  }
  return result;
}

}  // namespace crease::renderer
