// SPDX-License-Identifier: Apache-2.0
// crease.render: a SCENE.json (or the same as a dict) path-traced as `crease render` traces it,
// the beauty and each AOV an array viewing one rendered image.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "nodes/error.h"
#include "python/bindings.h"
#include "python/image_arrays.h"
#include "python/progress_callback.h"
#include "python/python_values.h"
#include "renderer/aov.h"
#include "renderer/integrator.h"
#include "renderer/render_output.h"
#include "renderer/render_scene.h"
#include "renderer/scene_file.h"

namespace crease::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

/// The key of an AOV group in render()'s result: "beauty", or the name its channels start
/// with ("albedo" for albedo.R/G/B, "N", "Z", ...).
std::string group_name(const renderer::Aov& aov) {
  if (aov.kind == renderer::AovKind::Beauty) return "beauty";
  const std::string& first = aov.channels.front();
  return first.substr(0, first.find('.'));
}

py::dict render(const py::handle& scene_value, std::optional<int> spp, bool preview,
                const std::optional<std::vector<std::string>>& aovs, std::optional<int> frame,
                const std::optional<fs::path>& folder, const py::object& progress) {
  if (spp && (*spp < 1 || *spp > renderer::kMaxSamples))
    throw_bad_input(fmt::format("spp: expected 1 to {} samples per pixel, got {}",
                                renderer::kMaxSamples, *spp));
  std::optional<nlohmann::json> document;
  fs::path path;
  if (is_path(scene_value)) {
    if (folder)
      throw_bad_input(
          "render: folder is for a scene given as a dict; a file's names are "
          "relative to its own folder");
    path = path_of(scene_value);
  } else if (py::isinstance<py::dict>(scene_value)) {
    document = json_value(scene_value, "");
  } else {
    throw_bad_input("render: expected a SCENE.json path or a dict of its contents");
  }
  const ProgressCallback on_pass(progress);

  std::shared_ptr<Image> pixels;
  std::vector<std::pair<std::string, renderer::Aov>> groups;
  {
    py::gil_scoped_release release;
    const renderer::SceneFile file =
        document ? renderer::read_scene_json(*document, "scene",
                                             folder.value_or(fs::current_path()), frame)
                 : renderer::read_scene_file(path, frame);
    const renderer::AovLayout layout = [&] {
      try {
        return renderer::AovLayout(aovs ? *aovs : file.aovs, file.scene.lights);
      } catch (const Error& e) {
        throw Error(e.kind(), fmt::format("aovs: {}", e.what()));
      }
    }();
    const renderer::RenderScene scene(file.scene);
    renderer::RenderOptions options;
    options.frame = frame.value_or(0);
    options.samples = spp.value_or(0);
    options.preview = preview;
    pixels = std::make_shared<Image>(renderer::render_image(
        scene, layout, options, [&](int done, int total) { on_pass.passes(done, total); }));
    for (const renderer::Aov& aov : layout.aovs())
      groups.emplace_back(aov.kind == renderer::AovKind::Light
                              ? file.scene.lights[std::size_t(aov.light)].name
                              : group_name(aov),
                          aov);
  }
  py::dict result, lights;
  for (const auto& [name, aov] : groups) {
    py::array array = channel_array(pixels, aov.offset, int(aov.channels.size()));
    if (aov.kind == renderer::AovKind::Light)
      lights[py::str(name)] = array;
    else
      result[py::str(name)] = array;
  }
  if (!lights.empty()) result["lights"] = lights;
  return result;
}

}  // namespace

void bind_render(py::module_& m) {
  m.def("render", &render, py::arg("scene"), py::kw_only(), py::arg("spp") = std::nullopt,
        py::arg("preview") = false, py::arg("aovs") = std::nullopt, py::arg("frame") = std::nullopt,
        py::arg("folder") = std::nullopt, py::arg("progress") = py::none(),
        R"(Path-traces a scene as crease render does, scene-linear ACEScg.

scene: a SCENE.json path, or its contents as a dict (file names in it relative to folder,
default the current directory). spp: samples per pixel (default the scene's). preview:
direct light only, one sample at each pixel's centre. aovs: names among albedo, N, Z,
diffuse, specular, lights (default the scene's "aovs", else all but lights). frame: the
frame number for frame tokens in file names and the sampler's key. progress: called as
progress(done, total) after each sample pass; it may raise to stop the render.

Returns a dict of float32 arrays (height, width, channels), each a view of one image: "beauty"
(R, G, B, A), "albedo", "N", "Z", "diffuse", "specular" as asked, and "lights" (a dict, light
name to its R, G, B) when asked. The GIL is released while it renders; Ctrl-C stops it
between passes with KeyboardInterrupt.)");
}

}  // namespace crease::python
