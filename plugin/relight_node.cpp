// SPDX-License-Identifier: Apache-2.0
// Relight: the path tracer of `crease render` (renderer/integrator.h) on the scene a SCENE.json
// describes, with the Detail input as every material's detail map (UV space, tangent-space D,
// A = validity), an optional key light from parameters, and the beauty (RGBA, ACEScg) as output.
// Interactive renders use the renderer's preview (direct light, one sample); the host's abort
// is checked after every sample pass. The subdivided geometry and its BVH are built once per
// scene file and shared by every render of the instance.
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "io/frame_set.h"
#include "nodes/error.h"
#include "plugin/host_threads.h"
#include "plugin/node_list.h"
#include "plugin/node_support.h"
#include "renderer/aov.h"
#include "renderer/integrator.h"
#include "renderer/render_scene.h"
#include "renderer/scene_file.h"

namespace crease::ofx {
namespace {

constexpr const char* kDetail = "Detail";
constexpr const char* kOutput = kOfxImageEffectOutputClipName;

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
  p.add_bool("key", "Key light", "Add a directional light", false);
  p.add_double3d("key_direction", "Key direction", "Toward the key light, world space (normalised)",
                 {0, 0, 1}, {-1e6, 1e6, -1, 1});
  p.add_rgb("key_irradiance", "Key irradiance",
            "On a surface facing the key light (ACEScg, linear)", {1, 1, 1});
  p.add_bool("interactive_preview", "Preview when interactive",
             "Direct light at one sample while the host renders for a viewer", true);
}

/// A scene file read once, with its geometry built: relighting reuses both.
struct LoadedScene {
  std::string path;
  std::optional<int> frame;
  render::SceneFile file;
  std::shared_ptr<const render::SceneGeometry> geometry;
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
    render::Scene scene = lit_scene(p, loaded->file.scene);
    scale_camera(scene.camera, a.scale);
    const ClipImage detail = fetch_image(*this, kDetail, a, std::nullopt, false);
    if (!detail.empty()) put_detail(p, detail, scene);
    const render::RenderScene ready(scene, loaded->geometry);
    const render::AovLayout beauty({}, scene.lights);

    render::RenderOptions options;
    options.frame = loaded->frame.value_or(0);
    options.samples = p.get_int("samples");
    options.preview = a.interactive && p.get_bool("interactive_preview");
    const int top = scene.camera.height;
    const Rect window = to_rows(a.window, top);
    const Rect region = intersect(window, Rect::from_size(scene.camera.width, top));
    const ClipImage output = fetch_image(*this, kOutput, a, a.window, true);
    const OutputPixels out(output, window, top);
    for_each_band(region, [&](const Rect& band) {
      render::render(ready, beauty, options, band, out.view(),
                     [&](int, int) { throw_if_aborted(); });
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
    loaded->file = render::read_scene_file(frame ? expand_frame_path(path, *frame) : path, frame);
    loaded->geometry = std::make_shared<render::SceneGeometry>(loaded->file.scene.meshes);
    scene_ = loaded;
    return loaded;
  }

  // The scene's camera, materials and lights (the geometry is shared), with the key light.
  static render::Scene lit_scene(const ParamValues& p, const render::Scene& from) {
    render::Scene s;
    s.camera = from.camera;
    s.materials = from.materials;
    s.lights = from.lights;
    s.samples = from.samples;
    s.max_depth = from.max_depth;
    if (p.get_bool("key")) {
      const auto d = p.get_double3d("key_direction");
      const auto e = p.get_double3d("key_irradiance");
      const Eigen::Vector3d v(d[0], d[1], d[2]);
      if (!(v.norm() > 0) || !std::isfinite(v.norm()))
        throw_bad_input("key direction: not a finite, non-zero vector");
      render::Light key;
      key.type = render::LightType::Directional;
      key.name = "key";
      key.direction = v.normalized().cast<float>();
      key.irradiance = render::Rgb(float(e[0]), float(e[1]), float(e[2]));
      s.lights.push_back(key);
    }
    return s;
  }

  // A proxy render: the camera's image and intrinsics scaled (pixel centres stay centres).
  static void scale_camera(crease::Camera& c, RenderScale scale) {
    if (scale.x == 1 && scale.y == 1) return;
    c.width = int(std::lround(c.width * scale.x));
    c.height = int(std::lround(c.height * scale.y));
    c.K.row(0) *= scale.x;
    c.K.row(1) *= scale.y;
  }

  static void put_detail(const ParamValues& p, const ClipImage& image, render::Scene& scene) {
    const InputPixels pixels(image, 0);
    require_vectors(pixels, kDetail);
    const ConstImageView& v = pixels.view();
    auto texture = std::make_shared<Image>(v.bounds(), 4);
    for (int y = v.bounds().y0; y < v.bounds().y1; ++y)
      for (int x = v.bounds().x0; x < v.bounds().x1; ++x) {
        const float* s = v.pixel(x, y);
        float* d = texture->pixel(x, y);
        for (int c = 0; c < 3; ++c) d[c] = s[c];
        d[3] = v.channels() > 3 ? s[3] : 1.0f;
      }
    const std::string material = p.get_string("detail_material");
    bool found = material.empty();
    for (render::Material& m : scene.materials) {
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
    // The beauty is radiance summed over each pixel's samples: the mesh's share of it is
    // coverage-weighted, i.e. premultiplied by A.
    out.set_string(kOfxImageEffectPropPreMultiplication, kOfxImagePreMultiplied);
  }

  mutable std::mutex mutex_;
  mutable std::shared_ptr<const LoadedScene> scene_;
};

}  // namespace

const NodeDefinition kRelightNode{
    "Relight",
    "org.crease.Relight",
    "Path-traced relighting of a SCENE.json (as `crease render`): the Detail input (UV-space "
    "difference map) on the materials, an optional key light, beauty RGBA in ACEScg. "
    "Interactive renders preview with direct light at one sample.",
    kOfxImageEffectRenderFullySafe,
    &describe,
    [](OfxImageEffectHandle h) -> std::unique_ptr<Effect> {
      return std::make_unique<RelightEffect>(h);
    }};

}  // namespace crease::ofx
