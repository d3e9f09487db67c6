// SPDX-License-Identifier: Apache-2.0
// ShapeFromShading: normals from one photo under one directional light, as `crease sfs --light`
// computes them (nodes/normals/shape_from_shading.h, the method's equations 1-2): the photo's
// working-space luminance, Imin/Imax from the subject's percentiles, numbers or a calibration
// sphere or card, an optional albedo, the derivative-of-Gaussian gradient and the bilateral
// denoise; or the light estimated from the mask's silhouette (`--estimate-light`). The
// gradient's and the filter's footprints widen the region of interest; the automatic range and
// the light estimate read the whole photo, so every tile uses the same numbers.
#include <cmath>

#include <fmt/format.h>

#include "io/colour.h"
#include "method/setting_text.h"
#include "nodes/error.h"
#include "nodes/image/luminance.h"
#include "nodes/normals/bilateral_normals.h"
#include "nodes/normals/intensity_range.h"
#include "nodes/normals/light_direction.h"
#include "nodes/normals/light_estimation.h"
#include "nodes/normals/shape_from_shading.h"
#include "plugin/effects/effect_list.h"
#include "plugin/support/effect_support.h"
#include "plugin/support/host_threads.h"
#include "plugin/support/normal_channels.h"

namespace crease::ofx {
namespace {

constexpr const char* kSource = "Source";
constexpr const char* kMask = "Mask";
constexpr const char* kAlbedo = "Albedo";
constexpr const char* kCalibration = "Calibration";
constexpr const char* kCalibrationMask = "CalibrationMask";
constexpr const char* kOutput = kOfxImageEffectOutputClipName;

enum RangeMode { kAuto = 0, kManual = 1 };
enum Calibration { kNone = 0, kSphere = 1, kCard = 2 };

// The parameters (then NormalChannels'), in the order hosts show them.
namespace text = setting_text;
const Double3DParam kLight{"light", "Light direction", text::kLight, {0, 0, 1}, {-1e6, 1e6, -1, 1}};
const BoolParam kEstimateLight{"estimate_light", "Estimate light",
                               std::string(text::kEstimateLight) +
                                   ", as `crease sfs --estimate-light`; the light direction above "
                                   "is then not used",
                               false};
const ChoiceParam kRange{"range",
                         "Intensity range",
                         std::string(text::kAutoRange) + "; manual: the numbers below",
                         {"auto", "manual"},
                         kAuto};
const DoubleParam kImin{"imin",
                        "Imin",
                        std::string("Manual range: ") + text::kImin + " (" + text::kIntensity + ")",
                        0.0,
                        {-1e6, 1e6, 0, 1}};
const DoubleParam kImax{"imax",
                        "Imax",
                        std::string("Manual range: ") + text::kImax + " (" + text::kIntensity + ")",
                        1.0,
                        {-1e6, 1e6, 0, 1}};
const ChoiceParam kCalibrationParam{"calibration",
                                    "Calibration",
                                    std::string("The Calibration input: ") + text::kCalibration +
                                        "; the mask is the CalibrationMask input",
                                    {"none", "sphere", "card"},
                                    kNone};
const DoubleParam kGradientSigma{
    "gradient_sigma", "Gradient sigma", text::kGradientSigma, 1.0, {0, 100, 0, 5}};
const BoolParam kDenoise{"denoise", "Denoise", text::kDenoise, false};
const DoubleParam kDenoiseSpatial{"denoise_spatial",
                                  "Denoise spatial sigma",
                                  text::kDenoiseSpatial,
                                  BilateralNormalsOptions{}.spatial_sigma,
                                  {0.01, 1000, 0.5, 10}};
const DoubleParam kDenoiseRange{"denoise_range",
                                "Denoise range sigma",
                                text::kDenoiseRange,
                                BilateralNormalsOptions{}.range_sigma_deg,
                                {0, 180, 0, 90}};
const DoubleParam kSaturation{
    "saturation", "Saturation", std::string(text::kSaturation) + "; 0: none", 0.0, {0, 1e6, 0, 2}};

void describe(const EffectDescriptor& d) {
  const auto colour = {kOfxImageComponentRGBA, kOfxImageComponentRGB, kOfxImageComponentAlpha};
  d.add_clip(kSource, colour, false);
  d.add_mask_clip(kMask);
  d.add_clip(kAlbedo, colour, true);
  // The calibration's fit reads the whole target.
  d.add_clip(kCalibration, colour, true, false);
  d.add_mask_clip(kCalibrationMask).set_int(kOfxImageEffectPropSupportsTiles, 0);
  d.add_output_clip();
  const ParamDefiner p = d.params();
  p.add(kLight);
  p.add(kEstimateLight);
  p.add(kRange);
  p.add(kImin);
  p.add(kImax);
  p.add(kCalibrationParam);
  p.add(kGradientSigma);
  p.add(kDenoise);
  p.add(kDenoiseSpatial);
  p.add(kDenoiseRange);
  p.add(kSaturation);
  NormalChannels::describe(p);
}

// The working-space luminance of a colour input over its bounds (grey inputs are copied).
Image luminance_of(const ConstImageView& colour) {
  Image grey(colour.bounds(), 1);
  LuminanceOptions luma;
  luma.weights = ColourConfig::current().luma();
  luminance(grey, colour, colour.bounds(), luma);
  return grey;
}

// Colour channels at or above `saturation` mark the pixel clipped (NaN), as `--saturation`.
void clip_saturated(Image& photo, float saturation) {
  if (!(saturation > 0)) return;
  const Rect b = photo.bounds();
  const int colour = std::min(photo.channels(), 3);
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) {
      float* p = photo.pixel(x, y);
      bool lost = false;
      for (int c = 0; c < colour; ++c) lost = lost || p[c] >= saturation;
      if (lost)
        for (int c = 0; c < colour; ++c) p[c] = std::nanf("");
    }
}

class ShapeFromShadingEffect final : public Effect {
 public:
  using Effect::Effect;

  std::optional<OfxRectD> region_of_definition(const FrameArgs& a) override {
    return connected_rod(*this, kSource, a.time);
  }

  void regions_of_interest(const FrameArgs& a, const OfxRectD& roi,
                           const RegionsOfInterest& out) override {
    const Settings s = settings(a.time, a.scale);
    const double r = s.source_footprint / std::min(a.scale.x, a.scale.y);
    OfxRectD need = grown(roi, r, r);
    if (whole_source(s))
      if (auto rod = connected_rod(*this, kSource, a.time)) need = *rod;
    out.set(kSource, need);
    out.set(kMask, need);
    out.set(kAlbedo, need);
    for (const char* whole : {kCalibration, kCalibrationMask})
      if (auto rod = connected_rod(*this, whole, a.time)) out.set(whole, *rod);
  }

  void render(const RenderArgs& a) override {
    Settings s = settings(a.time, a.scale);
    const int fp = s.source_footprint;
    const OfxRectI around{a.window.x1 - fp, a.window.y1 - fp, a.window.x2 + fp, a.window.y2 + fp};
    const std::optional<OfxRectI> need = whole_source(s) ? std::nullopt : std::optional(around);
    const InputOptions photo{true, true};
    const ClipImage source = fetch_image(*this, kSource, a, need, true);
    const ClipImage mask_image = fetch_image(*this, kMask, a, need, false);
    const ClipImage albedo_image = fetch_image(*this, kAlbedo, a, need, false);
    require_square_pixels(source);

    // The photo's luminance, and the albedo's (colour, never clipped), in the working space.
    Image photo_rgb = copy_of(InputPixels(source, 0, photo).view());
    clip_saturated(photo_rgb, s.saturation);
    const Image intensity = luminance_of(photo_rgb);
    const Rect frame = intensity.bounds();
    const InputPixels mask_pixels(mask_image, 0);
    const std::optional<Image> mask = mask_times_mix(mask_pixels.mask_channel(), 1.0, frame);
    Image albedo;
    if (!albedo_image.empty()) {
      albedo = luminance_of(InputPixels(albedo_image, 0, {true, false}).view());
      if (!albedo.bounds().contains(frame))
        throw_bad_input("the Albedo input does not cover the Source input");
    }

    if (s.estimate_light) {
      if (!mask) throw_bad_input("Estimate light needs the Mask input (the subject's silhouette)");
      LightEstimationOptions options;
      options.albedo = albedo.view();
      try {
        s.light = estimate_light(intensity, mask->view(), frame, options).light;
      } catch (const Error& e) {
        throw_bad_input(fmt::format("Estimate light: {}", e.what()));
      }
    }

    ShapeFromShadingOptions sfs;
    sfs.light = s.light;
    sfs.gradient.sigma = s.gradient_sigma;
    sfs.albedo = albedo.view();
    const IntensityRange range = intensity_range_of(a, s, intensity, mask, albedo);
    sfs.imin = range.imin;
    sfs.imax = range.imax;

    const Rect window = to_rows(a.window, 0);
    const ClipImage output = fetch_image(*this, kOutput, a, a.window, true);
    const OutputPixels out(output, window, 0);
    const ConstImageView mask_view = mask ? mask->view() : ConstImageView();
    if (!s.denoise) {
      for_each_band(intersect(window, frame), [&](const Rect& band) {
        shape_from_shading(out.view(), intensity, mask_view, band, sfs);
      });
    } else {
      // The filter reads the normals around the window: they are computed there first.
      const Rect around_rows =
          intersect(window.padded(bilateral_normals_footprint(s.bilateral)), frame);
      Image normals(around_rows, 4);
      for_each_band(around_rows, [&](const Rect& band) {
        shape_from_shading(normals, intensity, mask_view, band, sfs);
      });
      throw_if_aborted();
      for_each_band(intersect(window, frame), [&](const Rect& band) {
        bilateral_normals(out.view(), normals, band, s.bilateral);
      });
    }
    const NormalChannels channels = NormalChannels::from(params(a.time));
    if (!channels.is_native()) channels.encode(out.view(), intersect(window, frame));
    out.commit();
  }

 private:
  struct Settings {
    Eigen::Vector3f light;
    bool estimate_light = false;
    int range = kAuto, calibration = kNone;
    float imin = 0, imax = 1, gradient_sigma = 1, saturation = 0;
    bool denoise = false;
    BilateralNormalsOptions bilateral;
    int source_footprint = 0;  ///< pixels at the render scale: gradient plus filter
  };

  Settings settings(OfxTime time, RenderScale scale) const {
    const ParamValues p = params(time);
    Settings s;
    const auto light = p.get(kLight);
    // Normalised once, as `crease sfs --light` does before every node call.
    s.light = unit_light(Eigen::Vector3f(float(light[0]), float(light[1]), float(light[2])),
                         "the light parameter");
    s.estimate_light = p.get(kEstimateLight);
    s.range = p.get(kRange);
    s.calibration = p.get(kCalibrationParam);
    s.imin = float(p.get(kImin));
    s.imax = float(p.get(kImax));
    const double k = std::min(scale.x, scale.y);
    s.gradient_sigma = float(p.get(kGradientSigma) * k);
    s.saturation = float(p.get(kSaturation));
    s.denoise = p.get(kDenoise);
    s.bilateral.spatial_sigma = float(p.get(kDenoiseSpatial) * k);
    s.bilateral.range_sigma_deg = float(p.get(kDenoiseRange));
    ShapeFromShadingOptions sfs;
    sfs.gradient.sigma = s.gradient_sigma;
    s.source_footprint = shape_from_shading_footprint(sfs) +
                         (s.denoise ? bilateral_normals_footprint(s.bilateral) : 0);
    return s;
  }

  // The percentiles of the automatic range and the light estimate read the whole photo, so that
  // every tile uses the same numbers.
  static bool whole_source(const Settings& s) {
    return (s.range == kAuto && s.calibration != kSphere) || s.estimate_light;
  }

  static Image copy_of(const ConstImageView& v) {
    Image c(v.bounds(), v.channels());
    for (int y = v.bounds().y0; y < v.bounds().y1; ++y)
      std::copy_n(v.pixel(v.bounds().x0, y),
                  std::size_t(v.bounds().width()) * std::size_t(v.channels()),
                  c.pixel(v.bounds().x0, y));
    return c;
  }

  // Imin and Imax as `crease sfs` finds them: a sphere gives both; otherwise the percentiles or
  // the numbers, with Imax from a card when there is one.
  IntensityRange intensity_range_of(const RenderArgs& a, const Settings& s, const Image& intensity,
                                    const std::optional<Image>& mask, const Image& albedo) const {
    IntensityRange range;
    if (s.calibration != kNone) {
      const ClipImage target_image = fetch_image(*this, kCalibration, a, std::nullopt, false);
      if (target_image.empty())
        throw_bad_input("calibration is on but the Calibration input is not connected");
      const Image target = luminance_of(InputPixels(target_image, 0, {true, true}).view());
      const ClipImage target_mask_image =
          fetch_image(*this, kCalibrationMask, a, std::nullopt, false);
      const InputPixels target_mask_pixels(target_mask_image, 0);
      const std::optional<Image> target_mask =
          mask_times_mix(target_mask_pixels.mask_channel(), 1.0, target.bounds());
      const ConstImageView target_mask_view = target_mask ? target_mask->view() : ConstImageView();
      try {
        if (s.calibration == kSphere) {
          if (s.range != kAuto)
            throw_bad_input("a calibration sphere gives both Imin and Imax; set the range to auto");
          if (!target_mask)
            throw_bad_input(
                "a calibration sphere needs the CalibrationMask input (its silhouette)");
          range = calibrate_sphere(target, target_mask_view, target.bounds(), s.light);
        } else {
          range.imax = calibrate_card(target, target_mask_view, target.bounds());
        }
      } catch (const Error& e) {
        throw_bad_input(fmt::format("Calibration: {}", e.what()));
      }
    }
    if (s.calibration != kSphere) {
      const float card = range.imax;
      if (s.range == kAuto) {
        IntensityRangeOptions percentiles;
        percentiles.albedo = albedo.view();
        range = intensity_range(intensity, mask ? mask->view() : ConstImageView(),
                                intensity.bounds(), percentiles);
      } else {
        range = {s.imin, s.imax, 0};
      }
      if (s.calibration == kCard) range.imax = card;
    }
    if (!std::isfinite(range.imin) || !std::isfinite(range.imax) || !(range.imax > range.imin))
      throw_bad_input(fmt::format("Imax ({}) must exceed Imin ({}){}", range.imax, range.imin,
                                  s.range == kAuto && s.calibration == kNone
                                      ? ": the subject shows no shading inside the mask"
                                      : ""));
    return range;
  }

  std::vector<const char*> clip_names() const override {
    return {kSource, kMask, kAlbedo, kCalibration, kCalibrationMask, kOutput};
  }
};

}  // namespace

const EffectDefinition kShapeFromShadingDefinition{
    "ShapeFromShading",
    "org.crease.ShapeFromShading",
    1,  // version 1.0
    0,
    "Normals (RGB = unit xyz in camera space: x right, y up, z toward the camera; A = validity) "
    "from one photo under one directional light, as `crease sfs --light`. The Source is "
    "scene-linear colour in the working space (ACEScg); a premultiplied Source is "
    "unpremultiplied first. Mask: the subject (> 0.5).",
    kOfxImageEffectRenderFullySafe,
    &describe,
    [](OfxImageEffectHandle h) -> std::unique_ptr<Effect> {
      return std::make_unique<ShapeFromShadingEffect>(h);
    }};

}  // namespace crease::ofx
