// SPDX-License-Identifier: Apache-2.0
// Relight: the path tracer of `crease render` (renderer/integrator.h) on the scene a SCENE.json
// describes, with the Detail input as every material's detail map (UV space, tangent-space D,
// A = validity), the scene's lights (kept or not, with a gain) plus up to three lights from
// parameters, and as output the beauty or one AOV (RGB; A = the beauty's coverage), ACEScg.
// Interactive renders use the renderer's preview (direct light, one sample); the host's abort
// is checked after every sample pass. The subdivided geometry and its BVH are built once per
// scene file and shared by every render of the instance.
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/frame_set.h"
#include "nodes/error.h"
#include "nodes/image/copy_channels.h"
#include "plugin/effects/effect_list.h"
#include "plugin/support/effect_support.h"
#include "plugin/support/host_threads.h"
#include "renderer/aov.h"
#include "renderer/integrator.h"
#include "renderer/render_scene.h"
#include "renderer/scene_file.h"

namespace crease::ofx {
namespace {

constexpr const char* kDetail = "Detail";
constexpr const char* kOutput = kOfxImageEffectOutputClipName;
constexpr int kLightSlots = 3;

/// The `output` menu, in its order: the beauty, then the AOVs of renderer/aov.h, each with the
/// name AovLayout takes and its kind.
enum class Output { Beauty, Albedo, Normal, Depth, Diffuse, Specular, Light };
struct OutputAov {
  const char* name;
  renderer::AovKind kind;
};
constexpr OutputAov kOutputAovs[] = {
    {"", renderer::AovKind::Beauty},         {"albedo", renderer::AovKind::Albedo},
    {"N", renderer::AovKind::Normal},        {"Z", renderer::AovKind::Depth},
    {"diffuse", renderer::AovKind::Diffuse}, {"specular", renderer::AovKind::Specular},
    {"lights", renderer::AovKind::Light}};

// The parameter of light slot `slot` (1-based) named `what`: "light2_type".
std::string slot_param(int slot, const char* what) {
  return fmt::format("light{}{}{}", slot, *what ? "_" : "", what);
}

void describe(const EffectDescriptor& d) {
  // A texture is looked up anywhere: the whole image, never tiles.
  d.add_clip(kDetail, {kOfxImageComponentRGBA, kOfxImageComponentRGB}, true, false);
  d.add_output_clip();
  ParamDefiner p = d.params();
  p.add_string("scene_file", "SCENE.json",
               "The scene (camera, meshes, materials, lights); frame tokens (####, %04d, $F4, @) "
               "take the host's frame",
               true);
  p.add_int("samples", "Samples", "Samples per pixel (0: the scene's)", 0, 0, 1 << 20, 256);
  p.add_double("detail_strength", "Detail strength", "Weight of the Detail input (1 = as measured)",
               1.0, {-100, 100, 0, 2});
  p.add_choice("detail_mode", "Detail mode", "How the detail bends the shading normal",
               {"add", "rnm"}, 0);
  p.add_string("detail_material", "Detail material",
               "The material the Detail input goes on (empty: every material)", false);
  p.add_bool("scene_lights", "Scene lights", "Keep the lights the SCENE.json has", true);
  p.add_double("scene_light_gain", "Scene light gain",
               "Multiplies every scene light (irradiance or radiance)", 1.0, {0, 1e9, 0, 4});
  for (int i = 1; i <= kLightSlots; ++i) {
    const std::string label = fmt::format("Light {}", i);
    p.add_bool(slot_param(i, "").c_str(), label.c_str(),
               "Add this light to the scene's (named slot1, slot2, slot3 for the light AOV)",
               false);
    p.add_choice(slot_param(i, "type").c_str(), (label + " type").c_str(),
                 "directional: parallel light from a direction; sphere: an area light at a "
                 "position; environment: uniform light from every direction",
                 {"directional", "sphere", "environment"}, 0);
    p.add_double3d(slot_param(i, "direction").c_str(), (label + " direction").c_str(),
                   "Toward a directional light, world space (normalised)", {0, 0, 1},
                   {-1e6, 1e6, -1, 1});
    p.add_double3d(slot_param(i, "position").c_str(), (label + " position").c_str(),
                   "A sphere light's centre, world space (scene units)", {0, 0, 5},
                   {-1e9, 1e9, -10, 10});
    p.add_double(slot_param(i, "radius").c_str(), (label + " radius").c_str(),
                 "A sphere light's radius (scene units)", 0.5, {1e-6, 1e9, 0.01, 5});
    p.add_rgb(slot_param(i, "color").c_str(), (label + " colour").c_str(), "ACEScg, linear",
              {1, 1, 1});
    p.add_double(slot_param(i, "intensity").c_str(), (label + " intensity").c_str(),
                 "Times the colour: the irradiance on a surface facing a directional light, the "
                 "radiance of a sphere's surface or of the environment",
                 1.0, {0, 1e9, 0, 10});
  }
  // Not animated: clip preferences (which read it without a time) depend on it.
  p.add_choice("output", "Output",
               "beauty, or one AOV of `crease render`: albedo, N (world-space shading normal), "
               "Z (camera depth), diffuse, specular, or the light named below",
               {"beauty", "albedo", "N", "Z", "diffuse", "specular", "light"}, 0)
      .set_int(kOfxParamPropAnimates, 0);
  p.add_string("output_light", "Output light",
               "The light whose contribution `light` outputs: a scene light's name or slot1-3",
               false);
  d.properties().set_strings(kOfxImageEffectPropClipPreferencesSlaveParam, {"output"});
  p.add_bool("interactive_preview", "Preview when interactive",
             "Direct light at one sample while the host renders for a viewer", true);
}

/// A scene file read once, with its geometry built: relighting reuses both.
struct LoadedScene {
  std::string path;
  std::optional<int> frame;
  renderer::SceneFile file;
  std::shared_ptr<const renderer::SceneGeometry> geometry;
};

class RelightEffect final : public Effect {
 public:
  using Effect::Effect;

  std::optional<OfxRectD> region_of_definition(const FrameArgs& a) override {
    try {
      const crease::Camera& c = scene(params(a.time), a.time)->file.scene.camera;
      return OfxRectD{0, 0, double(c.width), double(c.height)};
    } catch (const Error&) {
      return std::nullopt;  // the render reports it
    }
  }

  void regions_of_interest(const FrameArgs& a, const OfxRectD&,
                           const RegionsOfInterest& out) override {
    if (auto rod = connected_rod(*this, kDetail, a.time)) out.set(kDetail, *rod);
  }

  void render(const RenderArgs& a) override {
    const ParamValues p = params(a.time);
    const std::shared_ptr<const LoadedScene> loaded = scene(p, a.time);
    renderer::Scene scene = lit_scene(p, loaded->file.scene);
    scale_camera(scene.camera, a.scale);
    const ClipImage detail = fetch_image(*this, kDetail, a, std::nullopt, false);
    if (!detail.empty()) put_detail(p, detail, scene);
    const renderer::RenderScene ready(scene, loaded->geometry);
    const auto output = Output(p.get_choice("output"));
    const renderer::AovLayout layout(output == Output::Beauty
                                         ? std::vector<std::string>{}
                                         : std::vector<std::string>{kOutputAovs[int(output)].name},
                                     scene.lights);
    const int rgb = output == Output::Beauty ? 0 : aov_offset(p, output, layout, scene.lights);
    // The output's channels in the full layout: the AOV's three (depth's one, repeated), then the
    // beauty's coverage.
    const std::vector<int> aov_channels = output == Output::Depth
                                              ? std::vector<int>{rgb, rgb, rgb, 3}
                                              : std::vector<int>{rgb, rgb + 1, rgb + 2, 3};

    renderer::RenderOptions options;
    options.frame = loaded->frame.value_or(0);
    options.samples = p.get_int("samples");
    options.preview = a.interactive && p.get_bool("interactive_preview");
    const int top = scene.camera.height;
    const Rect window = to_rows(a.window, top);
    const Rect region = intersect(window, Rect::from_size(scene.camera.width, top));
    const ClipImage image = fetch_image(*this, kOutput, a, a.window, true);
    const OutputPixels out(image, window, top);
    for_each_band(region, [&](const Rect& band) {
      // The beauty renders straight into the output; an AOV through the full layout, of which
      // the output keeps the AOV's three channels and the beauty's coverage.
      if (output == Output::Beauty) {
        renderer::render(ready, layout, options, band, out.view(),
                         [&](int, int) { throw_if_aborted(); });
        return;
      }
      Image all(band, layout.channels());
      renderer::render(ready, layout, options, band, all, [&](int, int) { throw_if_aborted(); });
      copy_channels(out.view(), all, band, {aov_channels});
    });
    out.commit();
  }

 private:
  std::shared_ptr<const LoadedScene> scene(const ParamValues& p, OfxTime time) const {
    const std::string path = p.get_string("scene_file");
    if (path.empty()) throw_bad_input("no SCENE.json: set the scene file");
    std::optional<int> frame;
    if (has_frame_token(path)) frame = int(std::lround(time));
    const std::lock_guard lock(mutex_);
    if (scene_ && scene_->path == path && scene_->frame == frame) return scene_;
    auto loaded = std::make_shared<LoadedScene>();
    loaded->path = path;
    loaded->frame = frame;
    loaded->file = renderer::read_scene_file(frame ? expand_frame_path(path, *frame) : path, frame);
    loaded->geometry = std::make_shared<renderer::SceneGeometry>(loaded->file.scene.meshes);
    scene_ = loaded;
    return loaded;
  }

  // The scene's camera, materials and lights (the geometry is shared), with the parameters'
  // lights: the scene's kept or not and scaled by the gain, then each enabled slot's. A scene
  // has at most one environment: a slot's replaces the scene's.
  static renderer::Scene lit_scene(const ParamValues& p, const renderer::Scene& from) {
    renderer::Scene s;
    s.camera = from.camera;
    s.materials = from.materials;
    s.samples = from.samples;
    s.max_depth = from.max_depth;
    std::vector<renderer::Light> added;
    int environment = 0;  // the slot that has one
    for (int i = 1; i <= kLightSlots; ++i) {
      if (!p.get_bool(slot_param(i, "").c_str())) continue;
      added.push_back(slot_light(p, i));
      if (added.back().type != renderer::LightType::Environment) continue;
      if (environment)
        throw_bad_input(fmt::format(
            "Light {} (slot{}): a scene has at most one environment light, and Light {} (slot{}) "
            "is one",
            i, i, environment, environment));
      environment = i;
    }
    if (p.get_bool("scene_lights")) {
      const float gain = float(p.get_double("scene_light_gain"));
      for (renderer::Light light : from.lights) {
        if (environment && light.type == renderer::LightType::Environment) continue;
        light.irradiance *= gain;
        light.radiance *= gain;
        s.lights.push_back(light);
      }
    }
    s.lights.insert(s.lights.end(), added.begin(), added.end());
    return s;
  }

  static renderer::Light slot_light(const ParamValues& p, int slot) {
    const auto vector = [&](const char* what) {
      const auto v = p.get_double3d(slot_param(slot, what).c_str());
      return Eigen::Vector3d(v[0], v[1], v[2]);
    };
    const Eigen::Vector3d colour =
        vector("color") * p.get_double(slot_param(slot, "intensity").c_str());
    renderer::Light light;
    light.name = fmt::format("slot{}", slot);  // not light<i>, the scene's unnamed lights' names
    switch (p.get_choice(slot_param(slot, "type").c_str())) {
      case 0: {
        const Eigen::Vector3d d = vector("direction");
        if (!(d.norm() > 0) || !std::isfinite(d.norm()))
          throw_bad_input(fmt::format("Light {} direction: not a finite, non-zero vector", slot));
        light.type = renderer::LightType::Directional;
        light.direction = d.normalized().cast<float>();
        light.irradiance = colour.cast<float>().array();
        break;
      }
      case 1:
        light.type = renderer::LightType::Sphere;
        light.centre = vector("position").cast<float>();
        light.radius = float(p.get_double(slot_param(slot, "radius").c_str()));
        light.radiance = colour.cast<float>().array();
        break;
      default:
        light.type = renderer::LightType::Environment;
        light.radiance = colour.cast<float>().array();
        break;
    }
    return light;
  }

  // The first channel of the AOV that `output` names (for a light AOV, the light that
  // output_light names).
  static int aov_offset(const ParamValues& p, Output output, const renderer::AovLayout& layout,
                        const std::vector<renderer::Light>& lights) {
    if (output != Output::Light) return layout.offset(kOutputAovs[int(output)].kind);
    const std::string name = p.get_string("output_light");
    std::string known;
    for (std::size_t i = 0; i < lights.size(); ++i) {
      if (lights[i].name == name) return layout.offset(renderer::AovKind::Light, int(i));
      known += (known.empty() ? "" : ", ") + lights[i].name;
    }
    throw_bad_input(fmt::format("output light: the scene has no light named '{}' (it has: {})",
                                name, known.empty() ? "none" : known));
  }

  // A proxy render: the camera's image and intrinsics scaled (pixel centres stay centres).
  static void scale_camera(crease::Camera& c, RenderScale scale) {
    if (scale.x == 1 && scale.y == 1) return;
    c.width = int(std::lround(c.width * scale.x));
    c.height = int(std::lround(c.height * scale.y));
    c.K.row(0) *= scale.x;
    c.K.row(1) *= scale.y;
  }

  static void put_detail(const ParamValues& p, const ClipImage& image, renderer::Scene& scene) {
    const InputPixels pixels(image, 0);
    require_vectors(pixels, kDetail);
    const ConstImageView& v = pixels.view();
    auto texture = std::make_shared<Image>(v.bounds(), 4);
    copy_channels(*texture, v, v.bounds(), {{0, 1, 2, v.channels() > 3 ? 3 : -1}, 1.0f});
    const std::string material = p.get_string("detail_material");
    bool found = material.empty();
    for (renderer::Material& m : scene.materials) {
      if (!material.empty() && m.name != material) continue;
      found = true;
      m.detail.map.image = texture;
      m.detail.strength = float(p.get_double("detail_strength"));
      m.detail.mode = p.get_choice("detail_mode") == 1 ? DetailMode::Rnm : DetailMode::Add;
    }
    if (!found)
      throw_bad_input(
          fmt::format("detail material: the scene has no material named '{}'", material));
  }

  void purge_caches() override {
    const std::lock_guard lock(mutex_);
    scene_.reset();
  }

  std::vector<const char*> clip_names() const override { return {kDetail, kOutput}; }

  void clip_preferences(const PropertySet& out) override {
    Effect::clip_preferences(out);
    // The beauty and the light-transport AOVs are radiance summed over each pixel's samples:
    // the mesh's share is coverage-weighted, i.e. premultiplied by A. N and Z are not: a unit
    // normal and a nearest depth, data beside the coverage.
    const auto output = Output(params(0).get_choice("output"));
    const bool data = output == Output::Normal || output == Output::Depth;
    out.set_string(kOfxImageEffectPropPreMultiplication,
                   data ? kOfxImageUnPreMultiplied : kOfxImagePreMultiplied);
  }

  mutable std::mutex mutex_;
  mutable std::shared_ptr<const LoadedScene> scene_;
};

}  // namespace

const EffectDefinition kRelightDefinition{
    "Relight",
    "org.crease.Relight",
    "Path-traced relighting of a SCENE.json (as `crease render`): the Detail input (UV-space "
    "difference map) on the materials, the scene's lights and up to three more, the beauty or one "
    "AOV as RGBA in ACEScg. "
    "Interactive renders preview with direct light at one sample.",
    kOfxImageEffectRenderFullySafe,
    &describe,
    [](OfxImageEffectHandle h) -> std::unique_ptr<Effect> {
      return std::make_unique<RelightEffect>(h);
    }};

}  // namespace crease::ofx
