// SPDX-License-Identifier: Apache-2.0
#include "renderer/scene_file.h"

#include <fmt/format.h>

#include "io/json_file.h"
#include "nodes/error.h"
#include "renderer/aov.h"
#include "renderer/scene_json.h"

namespace crease::renderer {
namespace fs = std::filesystem;
using namespace scene_json;

SceneFile read_scene_file(const fs::path& path, std::optional<int> frame) {
  SceneFile result = read_scene_json(read_json_file(path), path, path.parent_path(), frame);
  result.inputs.insert(result.inputs.begin(), path);
  return result;
}

SceneFile read_scene_json(const nlohmann::json& document, const fs::path& source,
                          const fs::path& folder, std::optional<int> frame) {
  SceneFile result;
  const JsonValue root(source, document, "");
  root.require_object({"camera", "meshes", "materials", "lights", "samples", "max_depth", "sampler",
                       "adaptive", "aovs"});
  const Reader reader{folder, frame, &result.inputs};
  Scene& scene = result.scene;

  scene.camera = read_scene_camera(root["camera"], reader);
  if (root.has("samples")) scene.samples = whole_number(root["samples"], 1, kMaxSamples);
  if (root.has("max_depth")) scene.max_depth = whole_number(root["max_depth"], 1, 1024);
  if (root.has("sampler")) {
    const std::string sampler = root["sampler"].string();
    if (sampler == "sobol")
      scene.sampler = Sampler::sobol;
    else if (sampler == "independent")
      scene.sampler = Sampler::independent;
    else
      root["sampler"].fail(
          fmt::format("unknown sampler \"{}\"; expected sobol or independent", sampler));
  }

  if (root.has("adaptive")) {
    const JsonValue a = root["adaptive"];
    a.require_object({"threshold", "min_samples"});
    if (!a.has("threshold")) a.fail("adaptive sampling needs a \"threshold\"");
    scene.adaptive.threshold = float(a["threshold"].number());
    if (!(scene.adaptive.threshold > 0 && scene.adaptive.threshold <= 1))
      a["threshold"].fail(
          fmt::format("expected a threshold in (0, 1], got {}", scene.adaptive.threshold));
    if (a.has("min_samples"))
      scene.adaptive.min_samples = whole_number(a["min_samples"], 2, 1 << 20);
  }

  scene.materials = read_materials(root["materials"], reader);
  const std::vector<JsonValue> meshes = root["meshes"].array();
  if (meshes.empty()) root["meshes"].fail("the scene holds no meshes");
  for (const JsonValue& m : meshes)
    scene.meshes.push_back(read_mesh(m, reader, scene.materials, scene.camera));

  scene.lights = read_lights(root["lights"], reader);

  result.aovs = AovLayout::default_names();
  if (root.has("aovs")) {
    result.aovs.clear();
    for (const JsonValue& name : root["aovs"].array())
      result.aovs.push_back(name.string("an AOV name (a string)"));
    try {
      (void)AovLayout(result.aovs, scene.lights);  // its check, here where the file is named
    } catch (const Error& e) {
      root["aovs"].fail(e.what());
    }
  }
  return result;
}

}  // namespace crease::renderer
