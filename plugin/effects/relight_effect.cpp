// SPDX-License-Identifier: Apache-2.0
// Relight: the path tracer of `crease render` (renderer/integrator.h) on the scene a SCENE.json
// describes, with the Detail input as every material's detail map (UV space, tangent-space D,
// A = validity), the scene's lights (kept or not, with a gain) plus up to three lights from
// parameters, and as output the beauty or one AOV (RGB; A = the beauty's coverage), ACEScg.
// Interactive renders use the renderer's preview (direct light, one sample); the host's abort
// is checked after every sample pass. The subdivided geometry and its BVH are built once per
// scene file and shared by every render of the instance.
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/frame_set.h"
#include "method/setting_text.h"
#include "nodes/error.h"
#include "nodes/image/copy_channels.h"
#include "nodes/image/same_bits.h"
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

// The parameters, in the order hosts show them. The light slots' are generated (light2_type)
// and kept alive for the host (it may hold the pointers).
namespace text = setting_text;
const StringParam kSceneFile{
    "scene_file", "SCENE.json",
    std::string(text::kSceneFile) + "; frame tokens (####, %04d, $F4, @) take the host's frame",
    true};
const IntParam kSamples{"samples", "Samples", std::string(text::kSamples) + " (0: the scene's)",
                        0,         0,         renderer::kMaxSamples,
                        256};
const DoubleParam kDetailStrength{"detail_strength",
                                  "Detail strength",
                                  "Weight of the Detail input (1 = as measured)",
                                  1.0,
                                  {-100, 100, 0, 2}};
enum Mode { kAdd = 0, kRnm = 1 };
const ChoiceParam kDetailMode{
    "detail_mode", "Detail mode", "How the detail bends the shading normal", {"add", "rnm"}, kAdd};
const StringParam kDetailMaterial{"detail_material", "Detail material",
                                  "The material the Detail input goes on (empty: every material)",
                                  false};
const BoolParam kSceneLights{"scene_lights", "Scene lights", "Keep the lights the SCENE.json has",
                             true};
const DoubleParam kSceneLightGain{"scene_light_gain",
                                  "Scene light gain",
                                  "Multiplies every scene light (irradiance or radiance)",
                                  1.0,
                                  {0, 1e9, 0, 4}};

enum SlotType { kDirectional = 0, kSphere = 1, kEnvironment = 2 };
struct LightSlot {
  GroupParam group;
  BoolParam enabled;
  ChoiceParam type;
  Double3DParam direction, position;
  DoubleParam radius;
  RgbParam colour;
  DoubleParam intensity;
};
const std::array<LightSlot, kLightSlots>& light_slots() {
  static const std::array<LightSlot, kLightSlots> slots = [] {
    std::array<LightSlot, kLightSlots> s;
    for (int i = 1; i <= kLightSlots; ++i) {
      const std::string name = fmt::format("light{}", i), label = fmt::format("Light {}", i);
      s[std::size_t(i - 1)] = {
          {name + "_group", label, fmt::format("A light added to the scene's (slot{})", i)},
          {name, label,
           "Add this light to the scene's (named slot1, slot2, slot3 for the light AOV)", false},
          {name + "_type",
           label + " type",
           "directional: parallel light from a direction; sphere: an area light at a position; "
           "environment: uniform light from every direction",
           {"directional", "sphere", "environment"},
           kDirectional},
          {name + "_direction",
           label + " direction",
           "Toward a directional light, world space (normalised)",
           {0, 0, 1},
           {-1e6, 1e6, -1, 1}},
          {name + "_position",
           label + " position",
           "A sphere light's centre, world space (scene units)",
           {0, 0, 5},
           {-1e9, 1e9, -10, 10}},
          {name + "_radius",
           label + " radius",
           "A sphere light's radius (scene units)",
           0.5,
           {1e-6, 1e9, 0.01, 5}},
          {name + "_color", label + " colour", "ACEScg, linear", {1, 1, 1}},
          {name + "_intensity",
           label + " intensity",
           "Times the colour: the irradiance on a surface facing a directional light, the "
           "radiance of a sphere's surface or of the environment",
           1.0,
           {0, 1e9, 0, 10}}};
    }
    return s;
  }();
  return slots;
}

// Not animated: clip preferences (which read it without a time) depend on it.
const ChoiceParam kOutputParam{
    "output",
    "Output",
    "beauty, or one AOV of `crease render`: albedo, N (world-space shading normal), Z (camera "
    "depth), diffuse, specular, or the light named below",
    {"beauty", "albedo", "N", "Z", "diffuse", "specular", "light"},
    0};
const StringParam kOutputLight{
    "output_light", "Output light",
    "The light whose contribution `light` outputs: a scene light's name or slot1-3", false};
const BoolParam kInteractivePreview{
    "interactive_preview", "Preview when interactive",
    std::string(text::kPreview) + ", while the host renders for a viewer", true};

const PageParam kScenePage{"scene_page", "Scene"};
const PageParam kLightsPage{"lights_page", "Lights"};
const PageParam kOutputPage{"output_page", "Output"};

void describe(const EffectDescriptor& d) {
  // A texture is looked up anywhere: the whole image, never tiles.
  d.add_clip(kDetail, {kOfxImageComponentRGBA, kOfxImageComponentRGB}, true, false);
  d.add_output_clip();
  const ParamDefiner params = d.params();
  const ParamDefiner scene = params.page(kScenePage);
  scene.add(kSceneFile);
  scene.add(kSamples);
  scene.add(kDetailStrength);
  scene.add(kDetailMode);
  scene.add(kDetailMaterial);
  const ParamDefiner lights = params.page(kLightsPage);
  lights.add(kSceneLights);
  lights.add(kSceneLightGain);
  for (const LightSlot& slot : light_slots()) {
    const ParamDefiner p = lights.group(slot.group);
    p.add(slot.enabled);
    p.add(slot.type);
    p.add(slot.direction);
    p.add(slot.position);
    p.add(slot.radius);
    p.add(slot.colour);
    p.add(slot.intensity);
  }
  const ParamDefiner output = params.page(kOutputPage);
  output.add(kOutputParam).set_int(kOfxParamPropAnimates, 0);
  output.add(kOutputLight);
  d.properties().set_strings(kOfxImageEffectPropClipPreferencesSlaveParam,
                             {kOutputParam.name.c_str()});
  output.add(kInteractivePreview);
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
      // The output's pixels are the camera's, whatever their aspect ratio: the program's image.
      return to_canonical({0, 0, c.width, c.height}, {}, pixel_aspect_ratio(*this, kOutput));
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
    scene.camera = scaled_camera(scene.camera, a.scale);
    const ClipImage detail = fetch_image(*this, kDetail, a, std::nullopt, false);
    if (!detail.empty()) put_detail(p, detail, scene);
    const renderer::RenderScene ready(scene, loaded->geometry);
    const auto output = Output(p.get(kOutputParam));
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
    options.samples = p.get(kSamples);
    options.preview = a.interactive && p.get(kInteractivePreview);
    const int top = scene.camera.height;
    const Rect window = to_rows(a.window, top);
    const Rect region = intersect(window, Rect::from_size(scene.camera.width, top));
    const ClipImage image = fetch_image(*this, kOutput, a, a.window, true);
    const OutputPixels out(image, window, top);
    for_each_band(region, [&](const Rect& band) {
      const std::shared_ptr<HitSlot> slot = hit_slot(band);
      const std::unique_lock held(slot->busy, std::try_to_lock);
      renderer::RenderOptions o = options;
      o.primary_hits = held.owns_lock() ? &slot->hits : nullptr;
      // The beauty renders straight into the output; an AOV through the full layout, of which
      // the output keeps the AOV's three channels and the beauty's coverage.
      if (output == Output::Beauty) {
        renderer::render(ready, layout, o, band, out.view(), [&](int, int) { throw_if_aborted(); });
        return;
      }
      Image all(band, layout.channels());
      renderer::render(ready, layout, o, band, all, [&](int, int) { throw_if_aborted(); });
      copy_channels(out.view(), all, band, {aov_channels});
    });
    out.commit();
  }

 private:
  std::shared_ptr<const LoadedScene> scene(const ParamValues& p, OfxTime time) const {
    const std::string path = p.get(kSceneFile);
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
    renderer::Scene s = from;  // camera, materials, samples, depth, sampler, adaptive sampling
    s.meshes.clear();          // the geometry is shared
    s.lights.clear();
    std::vector<renderer::Light> added;
    int environment = 0;  // the slot that has one
    for (int i = 1; i <= kLightSlots; ++i) {
      if (!p.get(light_slots()[std::size_t(i - 1)].enabled)) continue;
      added.push_back(slot_light(p, i));
      if (added.back().type != renderer::LightType::Environment) continue;
      if (environment)
        throw_bad_input(fmt::format(
            "Light {} (slot{}): a scene has at most one environment light, and Light {} (slot{}) "
            "is one",
            i, i, environment, environment));
      environment = i;
    }
    if (p.get(kSceneLights)) {
      const float gain = float(p.get(kSceneLightGain));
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
    const LightSlot& params = light_slots()[std::size_t(slot - 1)];
    const auto vector = [&](const auto& param) {
      const auto v = p.get(param);
      return Eigen::Vector3d(v[0], v[1], v[2]);
    };
    const Eigen::Vector3d colour = vector(params.colour) * p.get(params.intensity);
    renderer::Light light;
    light.name = fmt::format("slot{}", slot);  // not light<i>, the scene's unnamed lights' names
    switch (p.get(params.type)) {
      case kDirectional: {
        const Eigen::Vector3d d = vector(params.direction);
        if (!(d.norm() > 0) || !std::isfinite(d.norm()))
          throw_bad_input(fmt::format("Light {} direction: not a finite, non-zero vector", slot));
        light.type = renderer::LightType::Directional;
        light.direction = d.normalized().cast<float>();
        light.irradiance = colour.cast<float>().array();
        break;
      }
      case kSphere:
        light.type = renderer::LightType::Sphere;
        light.centre = vector(params.position).cast<float>();
        light.radius = float(p.get(params.radius));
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
    const std::string name = p.get(kOutputLight);
    std::string known;
    for (std::size_t i = 0; i < lights.size(); ++i) {
      if (lights[i].name == name) return layout.offset(renderer::AovKind::Light, int(i));
      known += (known.empty() ? "" : ", ") + lights[i].name;
    }
    throw_bad_input(fmt::format("output light: the scene has no light named '{}' (it has: {})",
                                name, known.empty() ? "none" : known));
  }

  void put_detail(const ParamValues& p, const ClipImage& image, renderer::Scene& scene) const {
    const InputPixels pixels(image, 0);
    require_vectors(pixels, kDetail);
    const ConstImageView& v = pixels.view();
    std::shared_ptr<const Image> texture = kept_detail(v);
    const std::string material = p.get(kDetailMaterial);
    bool found = material.empty();
    for (renderer::Material& m : scene.materials) {
      if (!material.empty() && m.name != material) continue;
      found = true;
      m.detail.map.image = texture;
      m.detail.strength = float(p.get(kDetailStrength));
      m.detail.mode = p.get(kDetailMode) == kRnm ? DetailMode::Rnm : DetailMode::Add;
    }
    if (!found)
      throw_bad_input(
          fmt::format("detail material: the scene has no material named '{}'", material));
  }

  /// The detail as a texture: the last render's texture when the host's pixels are the same
  /// bits, so that a render whose lights alone changed finds the same materials (the kept
  /// light records and shading points compare textures by identity, renderer/primary_hits.h).
  std::shared_ptr<const Image> kept_detail(const ConstImageView& v) const {
    auto texture = std::make_shared<Image>(v.bounds(), 4);
    copy_channels(*texture, v, v.bounds(), {{0, 1, 2, v.channels() > 3 ? 3 : -1}, 1.0f});
    const std::lock_guard lock(mutex_);
    if (detail_ && same_bits(*detail_, *texture)) return detail_;
    detail_ = texture;
    return texture;
  }

  void purge_caches() override {
    const std::lock_guard lock(mutex_);
    scene_.reset();
    hit_slots_.clear();
    detail_.reset();
  }

  std::vector<const char*> clip_names() const override { return {kDetail, kOutput}; }

  void clip_preferences(const PropertySet& out) override {
    Effect::clip_preferences(out);
    // The beauty and the light-transport AOVs are radiance summed over each pixel's samples:
    // the mesh's share is coverage-weighted, i.e. premultiplied by A. N and Z are not: a unit
    // normal and a nearest depth, data beside the coverage.
    const auto output = Output(params(0).get(kOutputParam));
    const bool data = output == Output::Normal || output == Output::Depth;
    out.set_string(kOfxImageEffectPropPreMultiplication,
                   data ? kOfxImageUnPreMultiplied : kOfxImagePreMultiplied);
  }

  /// A band's camera hits, kept between renders (renderer/primary_hits.h): dragging a light
  /// re-renders the same bands of the same geometry and camera.
  struct HitSlot {
    std::mutex busy;  ///< held by the render using it; another render of the band traces
    renderer::PrimaryHits hits{std::size_t(256) << 20};
  };
  std::shared_ptr<HitSlot> hit_slot(const Rect& band) const {
    const std::lock_guard lock(mutex_);
    const std::array<int, 4> key{band.x0, band.y0, band.x1, band.y1};
    if (hit_slots_.size() > 64 && !hit_slots_.count(key)) hit_slots_.clear();
    auto& slot = hit_slots_[key];
    if (!slot) slot = std::make_shared<HitSlot>();
    return slot;
  }

  mutable std::mutex mutex_;
  mutable std::shared_ptr<const LoadedScene> scene_;
  mutable std::map<std::array<int, 4>, std::shared_ptr<HitSlot>> hit_slots_;
  mutable std::shared_ptr<const Image> detail_;
};

}  // namespace

const EffectDefinition kRelightDefinition{
    "Relight",
    "org.crease.Relight",
    1,  // version 1.0
    0,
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
