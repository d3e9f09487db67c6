// SPDX-License-Identifier: Apache-2.0
// PhotometricStereo: normals (or albedo) from three to eight photos, one per light, as
// `crease sfs IMG1 IMG2 IMG3 ... --lights FILE` computes them (nodes/normals/photometric_stereo.h:
// the robust per-pixel fit), each light's direction and RGB intensity a parameter of its input.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "method/setting_text.h"
#include "nodes/error.h"
#include "nodes/image/copy_channels.h"
#include "nodes/normals/bilateral_normals.h"
#include "nodes/normals/light_direction.h"
#include "nodes/normals/photometric_stereo.h"
#include "plugin/effects/effect_list.h"
#include "plugin/support/denoise_params.h"
#include "plugin/support/effect_support.h"
#include "plugin/support/host_threads.h"
#include "plugin/support/normal_channels.h"

namespace crease::ofx {
namespace {

constexpr int kLights = 8, kRequired = 3;
constexpr const char* kMask = "Mask";
constexpr const char* kOutput = kOfxImageEffectOutputClipName;

// Per light: its clip and its parameters (the parameters' table, with the ones below), kept
// alive for the host (it may hold the pointers).
struct LightInput {
  std::string clip;
  GroupParam group;
  Double3DParam direction;
  RgbParam intensity;
};

// The default directions, around the view axis and 45° to 55° off it: the three required
// lights' (top, lower left, lower right) far from coplanar, so that a fresh node with its photos
// connected solves; the optional ones fill the gaps between them.
constexpr std::array<std::array<double, 3>, kLights> kDefaultDirections{
    {{0, 1, 1}, {-1, -1, 1}, {1, -1, 1}, {-1, 1, 1}, {1, 1, 1}, {-1, 0, 1}, {1, 0, 1}, {0, -1, 1}}};
const std::array<LightInput, kLights>& light_inputs() {
  static const std::array<LightInput, kLights> inputs = [] {
    std::array<LightInput, kLights> n;
    for (int i = 0; i < kLights; ++i)
      n[std::size_t(i)] = {
          fmt::format("Light{}", i + 1),
          {fmt::format("light{}_group", i + 1), fmt::format("Light {}", i + 1),
           fmt::format("The light of the Light{} input's photo", i + 1)},
          {fmt::format("light{}_direction", i + 1),
           fmt::format("Light {} direction", i + 1),
           "Toward the light of this input's photo, camera space (x right, y up, z toward the "
           "camera); normalised",
           kDefaultDirections[std::size_t(i)],
           {-1e6, 1e6, -1, 1}},
          {fmt::format("light{}_intensity", i + 1),
           fmt::format("Light {} intensity", i + 1),
           "The light's RGB brightness (linear): each photo is divided by it",
           {1, 1, 1}}};
    return n;
  }();
  return inputs;
}

enum Output { kNormals = 0, kAlbedo = 1 };
const ChoiceParam kOutputParam{
    "output",
    "Output",
    std::string("normals: RGB = unit xyz, A = validity; albedo: RGB = ") +
        setting_text::kAlbedoOutput + ", A = 1",
    {"normals", "albedo"},
    kNormals};

const PageParam kLightsPage{"lights_page", "Lights"};

void describe(const EffectDescriptor& d) {
  const ParamDefiner params = d.params();
  const ParamDefiner lights = params.page(kLightsPage);
  for (int i = 0; i < kLights; ++i) {
    const LightInput& n = light_inputs()[std::size_t(i)];
    d.add_clip(n.clip.c_str(),
               {kOfxImageComponentRGBA, kOfxImageComponentRGB, kOfxImageComponentAlpha},
               i >= kRequired);
    const ParamDefiner light = lights.group(n.group);
    light.add(n.direction);
    light.add(n.intensity);
  }
  d.add_mask_clip(kMask);
  d.add_output_clip();
  const ParamDefiner p = params.page(kControlsPage);
  p.add(kOutputParam);
  DenoiseParams::describe(p);
  NormalChannels::describe(p);
}

class PhotometricStereoEffect final : public Effect {
 public:
  using Effect::Effect;

  std::optional<OfxRectD> region_of_definition(const FrameArgs& a) override {
    return connected_rod(*this, light_inputs()[0].clip.c_str(), a.time);
  }

  void regions_of_interest(const FrameArgs& a, const OfxRectD& roi,
                           const RegionsOfInterest& out) override {
    const double r = footprint(a.time, a.scale) / std::min(a.scale.x, a.scale.y);
    for (const LightInput& n : light_inputs()) out.set(n.clip, grown(roi, r, r));
    out.set(kMask, grown(roi, r, r));
  }

  void render(const RenderArgs& a) override {
    const ParamValues params = this->params(a.time);
    const int fp = footprint(a.time, a.scale);
    const OfxRectI need{a.window.x1 - fp, a.window.y1 - fp, a.window.x2 + fp, a.window.y2 + fp};
    std::vector<ClipImage> images;
    std::vector<PhotometricLight> lights;
    for (int i = 0; i < kLights; ++i) {
      const LightInput& n = light_inputs()[std::size_t(i)];
      ClipImage image = fetch_image(*this, n.clip.c_str(), a, need, i < kRequired);
      if (image.empty()) continue;
      const auto d = params.get(n.direction);
      const auto e = params.get(n.intensity);
      PhotometricLight light;
      // Normalised as a --lights file's direction is (io/light_file.cpp), so both give the same
      // bits.
      light.direction = unit_light(Eigen::Vector3f(float(d[0]), float(d[1]), float(d[2])),
                                   fmt::format("light {}", i + 1));
      light.intensity = Eigen::Vector3f(float(e[0]), float(e[1]), float(e[2]));
      lights.push_back(light);
      images.push_back(std::move(image));
    }
    std::vector<InputPixels> photos;
    std::vector<ConstImageView> views;
    for (const ClipImage& image : images) {
      photos.emplace_back(image, 0, InputOptions{true, true});
      // The fit takes grey or RGB photos: the colour of RGBA, the grey of Alpha.
      const ConstImageView& v = photos.back().view();
      views.push_back(v.channels() == 4 ? v.channel_range(0, 3) : v);
    }
    const ClipImage mask_image = fetch_image(*this, kMask, a, need, false);
    const InputPixels mask_pixels(mask_image, 0);
    const Rect frame = views.front().bounds();
    const std::optional<Image> mask = mask_times_mix(mask_pixels.mask_channel(), 1.0, frame);

    const bool albedo_out = params.get(kOutputParam) == kAlbedo;
    const bool denoise = DenoiseParams::enabled(params) && !albedo_out;
    const Rect window = to_rows(a.window, 0);
    const Rect fit = intersect(denoise ? window.padded(fp) : window, frame);
    Image normals(fit, 4), albedo(albedo_out ? fit : Rect{}, 3);
    for_each_band(fit, [&](const Rect& band) {
      photometric_stereo(normals, albedo, views, lights, mask ? mask->view() : ConstImageView(),
                         band);
    });
    throw_if_aborted();

    const ClipImage output = fetch_image(*this, kOutput, a, a.window, true);
    const OutputPixels out(output, window, 0);
    const Rect region = intersect(window, frame);
    if (denoise) {
      const BilateralNormalsOptions bilateral = DenoiseParams::options(params, a.scale);
      for_each_band(region, [&](const Rect& band) {
        bilateral_normals(out.view(), normals, band, bilateral);
      });
    } else if (albedo_out) {
      copy_channels(out.view(), albedo, region, {{0, 1, 2, -1}, 1.0f});
    } else {
      copy_channels(out.view(), normals, region);
    }
    const NormalChannels channels = NormalChannels::from(params);
    if (!albedo_out && !channels.is_native()) channels.encode(out.view(), region);
    out.commit();
  }

 private:
  int footprint(OfxTime time, RenderScale scale) const {
    const ParamValues p = params(time);
    if (!DenoiseParams::enabled(p) || p.get(kOutputParam) == kAlbedo) return 0;
    return bilateral_normals_footprint(DenoiseParams::options(p, scale));
  }
  std::vector<const char*> clip_names() const override {
    std::vector<const char*> names;
    for (const LightInput& n : light_inputs()) names.push_back(n.clip.c_str());
    names.push_back(kMask);
    names.push_back(kOutput);
    return names;
  }
};

}  // namespace

const EffectDefinition kPhotometricStereoDefinition{
    "Photometric Stereo",
    "org.crease.PhotometricStereo",
    1,  // version 1.0
    0,
    "Normals (RGB = unit xyz in camera space, A = validity) or albedo from 3 to 8 photos of one "
    "viewpoint, each under its own distant light (direction and RGB intensity per input), as "
    "`crease sfs IMG1 IMG2 IMG3 ... --lights FILE`: robust per-pixel least squares. Photos are "
    "scene-linear (working space); premultiplied ones are unpremultiplied first.",
    kOfxImageEffectRenderFullySafe,
    &describe,
    [](OfxImageEffectHandle h) -> std::unique_ptr<Effect> {
      return std::make_unique<PhotometricStereoEffect>(h);
    }};

}  // namespace crease::ofx
