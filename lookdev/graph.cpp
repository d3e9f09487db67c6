// SPDX-License-Identifier: Apache-2.0
#include "lookdev/graph.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/atomic_output.h"
#include "io/json_file.h"
#include "nodes/error.h"

namespace crease::lookdev {
namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

/// A file name of a JSON file in `folder`, made absolute (and normalised) so that the cell's
/// SCENE.json, written elsewhere, names the same file.
void absolute(ordered_json& name, const fs::path& folder) {
  if (!name.is_string()) return;  // the readers have refused anything else already
  const fs::path p = name.get<std::string>();
  name = (p.is_absolute() ? p : folder / p).lexically_normal().string();
}

void absolute_camera(ordered_json& camera, const fs::path& folder) {
  if (camera.contains("capture")) absolute(camera["capture"], folder);
}

void absolute_maps(ordered_json& material, const fs::path& folder) {
  if (!material.contains("maps")) return;
  for (auto& [key, map] : material["maps"].items()) {
    if (map.is_object() && map.contains("file"))
      absolute(map["file"], folder);
    else
      absolute(map, folder);
  }
}

void absolute_lights(ordered_json& lights, const fs::path& folder) {
  for (ordered_json& l : lights)
    if (l.contains("map")) absolute(l["map"], folder);
}

ordered_json vector_json(const Eigen::Vector3f& v) {
  return ordered_json::array({double(v.x()), double(v.y()), double(v.z())});
}

/// `light` (its JSON as LOOKDEV.json gave it) with the place and direction of `turned`, the
/// light a sweep's step made of it.
void put_turned(ordered_json& light, const renderer::Light& turned) {
  switch (turned.type) {
    case renderer::LightType::Directional:
      light["direction"] = vector_json(turned.direction);
      break;
    case renderer::LightType::Sphere:
      light["center"] = vector_json(turned.centre);
      break;
    case renderer::LightType::Rect:
      light["center"] = vector_json(turned.centre);
      light["edge_u"] = vector_json(turned.edge_u);
      light["edge_v"] = vector_json(turned.edge_v);
      break;
    case renderer::LightType::Environment: {
      const Eigen::AngleAxisd turn(turned.orientation.cast<double>());
      light.erase("rotation_deg");
      light.erase("rotation_axis");
      if (turn.angle() != 0) {
        light["rotation_deg"] = turn.angle() * 180 / std::numbers::pi;
        light["rotation_axis"] = vector_json(turn.axis().cast<float>());
      }
      break;
    }
  }
}

/// The variant's override of one material onto its SCENE.json object (`folder`: LOOKDEV.json's).
void put_material_override(ordered_json& material, const nlohmann::json& o,
                           const fs::path& folder) {
  for (const char* key : {"albedo", "roughness", "specular", "mean_free_path"})
    if (o.contains(key)) material[key] = o[key];
  if (!o.contains("detail")) return;
  if (o["detail"].is_null()) {
    if (material.contains("maps")) {
      material["maps"].erase("detail");
      if (material["maps"].empty()) material.erase("maps");
    }
    return;
  }
  // A new file keeps the scene's strength and mode unless given; without one only they change.
  ordered_json& detail = material["maps"]["detail"];
  if (!detail.is_object()) detail = ordered_json::object();
  for (auto& [key, value] : o["detail"].items()) detail[key] = value;
  if (o["detail"].contains("file")) absolute(detail["file"], folder);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

LookdevGraphPaths::LookdevGraphPaths(const fs::path& g)
    : graph(g), frames(g.parent_path() / (g.stem().string() + ".frames")) {}

fs::path LookdevGraphPaths::scene(int frame) const {
  return frames / fmt::format("{:04}.json", frame);
}

fs::path LookdevGraphPaths::render(int frame) const {
  return frames / fmt::format("{:04}.exr", frame);
}

int lookdev_frame(const renderer::LookdevFile& file, int camera, int lighting, int variant) {
  return 1 + (camera * int(file.rig.size()) + lighting) * int(file.variants.size()) + variant;
}

ordered_json lookdev_cell_scene(const renderer::LookdevFile& file, const nlohmann::json& look,
                                const nlohmann::json& scene_document, int camera, int lighting,
                                int variant) {
  ordered_json scene = scene_document;
  const fs::path look_folder = file.path.parent_path(),
                 scene_folder = file.scene_path.parent_path();
  absolute_camera(scene["camera"], scene_folder);
  for (ordered_json& m : scene["meshes"]) absolute(m["obj"], scene_folder);
  for (auto& [name, material] : scene["materials"].items()) absolute_maps(material, scene_folder);

  if (look.contains("cameras")) {
    scene["camera"] = look["cameras"][std::size_t(camera)]["camera"];
    absolute_camera(scene["camera"], look_folder);
  }
  const nlohmann::json& v = look["variants"][std::size_t(variant)];
  if (v.contains("meshes"))
    for (std::size_t m = 0; m < v["meshes"].size(); ++m) {
      const nlohmann::json& o = v["meshes"][m];
      if (o.contains("obj")) {
        scene["meshes"][m]["obj"] = o["obj"];
        absolute(scene["meshes"][m]["obj"], look_folder);
      }
      if (o.contains("subdiv")) scene["meshes"][m]["subdiv"] = o["subdiv"];
    }
  if (v.contains("materials"))
    for (auto& [name, o] : v["materials"].items())
      put_material_override(scene["materials"][name], o, look_folder);

  const renderer::LookdevLighting& condition = file.rig[std::size_t(lighting)];
  const std::string entry_name = condition.sweep.empty() ? condition.name : condition.sweep;
  for (const nlohmann::json& entry : look["lights"]) {
    if (entry["name"] != entry_name) continue;
    ordered_json lights = entry["lights"];
    absolute_lights(lights, look_folder);
    if (entry.contains("sweep"))
      for (std::size_t i = 0; i < lights.size(); ++i)
        if (condition.lights[i].name == entry["sweep"]["light"])
          put_turned(lights[i], condition.lights[i]);
    scene["lights"] = lights;
  }
  return scene;
}

int write_lookdev_graph(const renderer::LookdevFile& file, const LookdevGraphPaths& paths, int spp,
                        bool preview) {
  const int frames = int(file.cameras.size() * file.rig.size() * file.variants.size());
  fs::create_directories(paths.frames);
  const nlohmann::json look = read_json_file(file.path),
                       scene_document = read_json_file(file.scene_path);
  for (int c = 0; c < int(file.cameras.size()); ++c)
    for (int l = 0; l < int(file.rig.size()); ++l)
      for (int v = 0; v < int(file.variants.size()); ++v) {
        const int frame = lookdev_frame(file, c, l, v);
        const fs::path scene = paths.scene(frame);
        const std::string text =
            lookdev_cell_scene(file, look, scene_document, c, l, v).dump(2) + '\n';
        // A frame whose scene is unchanged keeps its render; any other render in the folder is
        // an earlier graph's, which --report-only must not take for this one's.
        if (fs::exists(scene) && read_text(scene) == text) continue;
        fs::remove(paths.render(frame));
        AtomicOutput out(scene, {file.path, file.scene_path});
        std::ofstream f(out.temporary(), std::ios::binary);
        f << text;
        f.close();
        if (!f) throw_processing(fmt::format("{}: writing failed", scene.string()));
        out.commit();
      }
  const std::string stem = paths.frames.filename().string();
  ordered_json step{{"name", "lookdev_render"},
                    {"op", "render"},
                    {"inputs", {{"scene", stem + "/####.json"}}},
                    {"outputs", {{"output", stem + "/####.exr"}}}};
  if (preview)
    step["params"] = {{"preview", true}};
  else if (spp > 0)
    step["params"] = {{"spp", spp}};
  AtomicOutput out(paths.graph, {file.path, file.scene_path});
  write_json_text(out.temporary(), paths.graph.string(), ordered_json{{"steps", {step}}});
  out.commit();
  return frames;
}

}  // namespace crease::lookdev
