// SPDX-License-Identifier: Apache-2.0
// ShapeFromShading: normals from one photo under one directional light, as `crease sfs --light`
// computes them (nodes/normals/shape_from_shading.h, the method's equations 1-2): the photo's
// working-space luminance, Imin/Imax from the subject's percentiles, numbers or a calibration
// sphere or card, an optional albedo, the derivative-of-Gaussian gradient and the bilateral
// denoise; or the light estimated from the mask's silhouette (`--estimate-light`). The
// gradient's and the filter's footprints widen the region of interest; the automatic range and
// the light estimate read the whole photo, so every tile uses the same numbers. With the
// Refine parameter it refines the formula's normals by optimisation, as `crease sfs --refine`
// (method/formula_refinement.h); with the PriorDepth input (and the photo's camera file) it
// refines that prior shape against the photo instead, as `crease sfs --prior-depth`
// (method/prior_shape.h). Either is a global solve over the whole photo, made once and kept for
// the other tiles of the same render.
#include <memory>
#include <mutex>
#include <vector>

#include "io/camera_file.h"
#include "method/formula_refinement.h"
#include "method/intensity_range_choice.h"
#include "method/light_choice.h"
#include "method/prior_shape.h"
#include "method/setting_text.h"
#include "method/working_photo.h"
#include "nodes/error.h"
#include "nodes/image/copy_channels.h"
#include "nodes/image/gradient.h"
#include "nodes/image/same_bits.h"
#include "nodes/normals/bilateral_normals.h"
#include "nodes/normals/shape_from_shading.h"
#include "plugin/effects/effect_list.h"
#include "plugin/support/denoise_params.h"
#include "plugin/support/effect_support.h"
#include "plugin/support/host_threads.h"
#include "plugin/support/normal_channels.h"

namespace crease::ofx {
namespace {

// The Filter context's input, so that a host with only that context can run the node.
constexpr const char* kSource = kOfxImageEffectSimpleSourceClipName;
constexpr const char* kMask = "Mask";
constexpr const char* kAlbedo = "Albedo";
constexpr const char* kCalibration = "Calibration";
constexpr const char* kCalibrationMask = "CalibrationMask";
constexpr const char* kPriorDepth = "PriorDepth";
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
    "gradient_sigma", "Gradient sigma", text::kGradientSigma, 1.0, {0, kMaxGradientSigma, 0, 5}};
const BoolParam kRefine{"refine", "Refine",
                        std::string(text::kRefine) + ", as `crease sfs --refine`", false};
const IntParam kRefineIterations{"refine_iterations",
                                 "Refine iterations",
                                 text::kRefineIterations,
                                 SfsRefinementOptions{}.iterations,
                                 1,
                                 100000,
                                 500};
const BoolParam kSilhouette{"silhouette", "Silhouette mask",
                            std::string(text::kSilhouette) +
                                "; with Refine and the Mask input, as `crease sfs --silhouette`",
                            false};
const StringParam kCameraFile{"camera_file", "Camera",
                              std::string(text::kPriorCamera) +
                                  "; with the PriorDepth input (channel 0: the prior's camera z, "
                                  "in the camera's units) " +
                                  text::kPriorDepth,
                              true};
const IntParam kPriorIterations{"prior_iterations",
                                "Prior iterations",
                                text::kPriorIterations,
                                PriorShape{}.iterations,
                                1,
                                1000,
                                30};
const DoubleParam kAlbedoSigma{
    "albedo_sigma", "Albedo sigma", text::kAlbedoSigma, PriorShape{}.albedo_sigma, {0, 30, 0, 30}};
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
  // The refinement against it reads the whole prior.
  d.add_clip(kPriorDepth, colour, true, false);
  d.add_output_clip();
  const ParamDefiner p = d.params().page(kControlsPage);
  p.add(kLight);
  p.add(kEstimateLight);
  p.add(kRange);
  p.add(kImin);
  p.add(kImax);
  p.add(kCalibrationParam);
  p.add(kGradientSigma);
  p.add(kRefine);
  p.add(kRefineIterations);
  p.add(kSilhouette);
  p.add(kCameraFile);
  p.add(kPriorIterations);
  p.add(kAlbedoSigma);
  DenoiseParams::describe(p);
  p.add(kSaturation);
  NormalChannels::describe(p);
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
    if (whole_source(s) || s.refine || prior_connected(a.time))
      if (auto rod = connected_rod(*this, kSource, a.time)) need = *rod;
    out.set(kSource, need);
    out.set(kMask, need);
    out.set(kAlbedo, need);
    for (const char* whole : {kCalibration, kCalibrationMask, kPriorDepth})
      if (auto rod = connected_rod(*this, whole, a.time)) out.set(whole, *rod);
  }

  void render(const RenderArgs& a) override {
    Settings s = settings(a.time, a.scale);
    const int fp = s.source_footprint;
    const OfxRectI around{a.window.x1 - fp, a.window.y1 - fp, a.window.x2 + fp, a.window.y2 + fp};
    const bool against_prior = prior_connected(a.time);
    if (against_prior && s.refine)
      throw_bad_input("Refine and the PriorDepth input exclude each other (both refine the shape)");
    const std::optional<OfxRectI> need =
        whole_source(s) || s.refine || against_prior ? std::nullopt : std::optional(around);
    const InputOptions photo{true, true};
    const ClipImage source = fetch_image(*this, kSource, a, need, true);
    const ClipImage mask_image = fetch_image(*this, kMask, a, need, false);
    const ClipImage albedo_image = fetch_image(*this, kAlbedo, a, need, false);
    require_square_pixels(source);
    // Against a prior, rows are the camera's (row 0 at the top of its image), since its K maps
    // to them; otherwise any top will do.
    const std::optional<Camera> camera =
        against_prior ? std::optional(prior_camera(a)) : std::nullopt;
    const int top = camera ? camera->height : 0;

    // The photo's luminance, and the albedo's (colour, never clipped), in the working space.
    const InputPixels source_pixels(source, top, photo);
    Image photo_rgb(source_pixels.view().bounds(), source_pixels.view().channels());
    copy_channels(photo_rgb, source_pixels.view(), photo_rgb.bounds());
    mark_clipped(photo_rgb, ConstImageView(),
                 s.saturation > 0 ? std::optional(s.saturation) : std::nullopt);
    const Image intensity = working_luminance(photo_rgb);
    const Rect frame = intensity.bounds();
    const InputPixels mask_pixels(mask_image, top);
    const std::optional<Image> mask = mask_times_mix(mask_pixels.mask_channel(), 1.0, frame);
    Image albedo;
    if (!albedo_image.empty()) {
      albedo = working_luminance(InputPixels(albedo_image, top, {true, false}).view());
      if (!albedo.bounds().contains(frame))
        throw_bad_input("the Albedo input does not cover the Source input");
    }

    if (s.estimate_light) {
      if (!mask) throw_bad_input("Estimate light needs the Mask input (the subject's silhouette)");
      s.light = estimated_light(intensity, mask->view(), albedo, "Estimate light");
    }

    ShapeFromShadingOptions sfs;
    sfs.light = s.light;
    sfs.gradient.sigma = s.gradient_sigma;
    sfs.albedo = albedo.view();
    const IntensityRange range = intensity_range_of(a, s, intensity, mask, albedo).range;
    sfs.imin = range.imin;
    sfs.imax = range.imax;

    const Rect window = to_rows(a.window, top);
    const ClipImage output = fetch_image(*this, kOutput, a, a.window, true);
    const OutputPixels out(output, window, top);
    const ConstImageView mask_view = mask ? mask->view() : ConstImageView();
    if (against_prior || s.refine) {
      const std::shared_ptr<const Image> normals =
          against_prior
              ? prior_normals(a, *camera, s, shading_of(intensity, albedo), mask_view, range)
              : refined_normals(s, sfs, intensity, albedo, mask_view, range);
      if (!s.denoise) {
        copy_channels(out.view(), *normals, intersect(window, frame));
      } else {
        for_each_band(intersect(window, frame), [&](const Rect& band) {
          bilateral_normals(out.view(), *normals, band, s.bilateral);
        });
      }
    } else if (!s.denoise) {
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
    Eigen::Vector3f light{0, 0, 1};
    bool estimate_light = false;
    int range = kAuto, calibration = kNone;
    float imin = 0, imax = 1, gradient_sigma = 1, saturation = 0;
    bool refine = false, silhouette = false;
    int refine_iterations = 0;
    bool denoise = false;
    BilateralNormalsOptions bilateral;
    int source_footprint = 0;  ///< pixels at the render scale: gradient plus filter
  };

  Settings settings(OfxTime time, RenderScale scale) const {
    const ParamValues p = params(time);
    Settings s;
    const auto light = p.get(kLight);
    s.estimate_light = p.get(kEstimateLight);
    // Normalised once, as `crease sfs --light` does before every node call.
    if (!s.estimate_light)
      s.light = given_light(Eigen::Vector3f(float(light[0]), float(light[1]), float(light[2])),
                            "the light parameter");
    s.range = p.get(kRange);
    s.calibration = p.get(kCalibrationParam);
    s.imin = float(p.get(kImin));
    s.imax = float(p.get(kImax));
    const double k = std::min(scale.x, scale.y);
    s.gradient_sigma = float(p.get(kGradientSigma) * k);
    s.saturation = float(p.get(kSaturation));
    s.refine = p.get(kRefine);
    s.refine_iterations = p.get(kRefineIterations);
    s.silhouette = p.get(kSilhouette);
    s.denoise = DenoiseParams::enabled(p);
    s.bilateral = DenoiseParams::options(p, scale);
    ShapeFromShadingOptions sfs;
    sfs.gradient.sigma = s.gradient_sigma;
    s.source_footprint = shape_from_shading_footprint(sfs) +
                         (s.denoise ? bilateral_normals_footprint(s.bilateral) : 0);
    return s;
  }

  bool prior_connected(OfxTime time) const {
    return connected_rod(*this, kPriorDepth, time).has_value();
  }

  /// The camera file's camera at the render scale (a proxy render's image and intrinsics
  /// scaled; pixel centres stay centres).
  Camera prior_camera(const RenderArgs& a) const {
    const std::string path = params(a.time).get(kCameraFile);
    if (path.empty())
      throw_bad_input("the PriorDepth input needs the camera file (the photo's camera JSON)");
    return scaled_camera(read_camera_file(path), a.scale);
  }

  /// The photo's normals refined against the PriorDepth input, over the whole photo: computed
  /// once for a render's tiles (and kept while the inputs and settings are the same bits).
  std::shared_ptr<const Image> prior_normals(const RenderArgs& a, const Camera& camera,
                                             const Settings& s, const Image& shading,
                                             const ConstImageView& mask,
                                             const IntensityRange& range) const {
    const ParamValues p = params(a.time);
    const ClipImage prior_image = fetch_image(*this, kPriorDepth, a, std::nullopt, false);
    const InputPixels prior_pixels(prior_image, camera.height);
    Image depth(prior_pixels.view().bounds(), 1);
    copy_channels(depth, prior_pixels.view(), depth.bounds(), {{0}, 1.0f});
    PriorShape settings;
    settings.albedo_sigma = p.get(kAlbedoSigma) * std::min(a.scale.x, a.scale.y);
    settings.iterations = p.get(kPriorIterations);
    std::vector<double> numbers{0, double(camera.width), double(camera.height),
                                settings.albedo_sigma, double(settings.iterations)};
    numbers.insert(numbers.end(), camera.K.data(), camera.K.data() + camera.K.size());
    const WholeKey key = whole_key({shading, depth, single_channel(mask)}, s, range, numbers);
    return cached(key, [&] {
      settings.progress = [this](const PriorRefinementProgress&) { throw_if_aborted(); };
      auto normals = std::make_shared<Image>(shading.bounds(), 4);
      refine_prior_shape(*normals, {}, shading, depth, mask, camera, s.light, range, settings,
                         "the PriorDepth input with the camera " + p.get(kCameraFile));
      return normals;
    });
  }

  /// The formula's normals over the whole photo refined (Refine), cached as prior_normals; the
  /// shading the refinement reads (the albedo divided out) is made only when the cache misses.
  std::shared_ptr<const Image> refined_normals(const Settings& s,
                                               const ShapeFromShadingOptions& sfs,
                                               const Image& intensity, const Image& albedo,
                                               const ConstImageView& mask,
                                               const IntensityRange& range) const {
    if (s.silhouette && mask.empty())
      throw_bad_input("Silhouette mask needs the Mask input (whose outline it describes)");
    const WholeKey key =
        whole_key({intensity, albedo, single_channel(mask)}, s, range,
                  {1, s.gradient_sigma, double(s.refine_iterations), double(s.silhouette)});
    return cached(key, [&] {
      const Rect frame = intensity.bounds();
      Image formula(frame, 4);
      for_each_band(frame, [&](const Rect& band) {
        shape_from_shading(formula, intensity, mask, band, sfs);
      });
      FormulaRefinement settings;
      settings.iterations = s.refine_iterations;
      settings.silhouette = s.silhouette;
      settings.progress = [this](const SfsRefinementProgress&) { throw_if_aborted(); };
      auto normals = std::make_shared<Image>(frame, 4);
      refine_formula_normals(*normals, formula, shading_of(intensity, albedo), mask, s.light, range,
                             settings);
      return normals;
    });
  }

  /// What a whole-photo solve depends on: its images' bits and its numbers (the first says
  /// which solve it is).
  struct WholeKey {
    std::vector<Image> images;
    std::vector<double> numbers;
    bool same(const WholeKey& o) const {
      if (images.size() != o.images.size() || numbers != o.numbers) return false;
      for (std::size_t i = 0; i < images.size(); ++i)
        if (!same_bits(images[i], o.images[i])) return false;
      return true;
    }
  };
  static WholeKey whole_key(std::vector<Image> images, const Settings& s,
                            const IntensityRange& range, std::vector<double> numbers) {
    numbers.insert(numbers.end(), {s.light.x(), s.light.y(), s.light.z(), range.imin, range.imax});
    return {std::move(images), std::move(numbers)};
  }
  static Image single_channel(const ConstImageView& mask) {
    if (mask.empty()) return Image();
    Image out(mask.bounds(), 1);
    copy_channels(out, mask, mask.bounds(), {{0}, 1.0f});
    return out;
  }
  /// The cached result for `key`, or `solve`'s, kept in its place.
  template <class Solve>
  std::shared_ptr<const Image> cached(const WholeKey& key, Solve&& solve) const {
    const std::lock_guard lock(whole_mutex_);
    if (whole_ && whole_->key.same(key)) return whole_->normals;
    std::shared_ptr<const Image> normals = solve();
    whole_ = std::make_shared<WholeResult>(WholeResult{key, normals});
    return normals;
  }
  struct WholeResult {
    WholeKey key;
    std::shared_ptr<const Image> normals;
  };
  mutable std::mutex whole_mutex_;
  mutable std::shared_ptr<const WholeResult> whole_;

  void purge_caches() override {
    const std::lock_guard lock(whole_mutex_);
    whole_.reset();
  }

  // The percentiles of the automatic range and the light estimate read the whole photo, so that
  // every tile uses the same numbers.
  static bool whole_source(const Settings& s) {
    return reads_whole_photo(range_choice(s)) || s.estimate_light;
  }

  // The range and calibration parameters as method/intensity_range_choice.h takes them (without
  // the calibration's images, which only a render fetches).
  static IntensityRangeChoice range_choice(const Settings& s) {
    IntensityRangeChoice choice;
    if (s.range != kAuto) choice.given = {s.imin, s.imax};
    choice.target = s.calibration == kSphere ? CalibrationTarget::Sphere
                    : s.calibration == kCard ? CalibrationTarget::Card
                                             : CalibrationTarget::None;
    choice.names = {"the Source input",          "Calibration",
                    "the manual range",          "set the range to auto",
                    "the CalibrationMask input", "the Mask input"};
    return choice;
  }

  // Imin and Imax as `crease sfs` finds them (method/intensity_range_choice.h).
  ChosenIntensityRange intensity_range_of(const RenderArgs& a, const Settings& s,
                                          const Image& intensity, const std::optional<Image>& mask,
                                          const Image& albedo) const {
    IntensityRangeChoice choice = range_choice(s);
    Image target, target_mask;
    if (s.calibration != kNone) {
      const ClipImage target_image = fetch_image(*this, kCalibration, a, std::nullopt, false);
      if (target_image.empty())
        throw_bad_input("calibration is on but the Calibration input is not connected");
      target = working_luminance(InputPixels(target_image, 0, {true, true}).view());
      const ClipImage target_mask_image =
          fetch_image(*this, kCalibrationMask, a, std::nullopt, false);
      const InputPixels target_mask_pixels(target_mask_image, 0);
      if (std::optional<Image> m =
              mask_times_mix(target_mask_pixels.mask_channel(), 1.0, target.bounds()))
        target_mask = std::move(*m);
      choice.target_luminance = target;
      choice.target_mask = target_mask;
    }
    if (!mask) choice.names.subject = "the image";
    return choose_intensity_range(choice, intensity, mask ? mask->view() : ConstImageView(), albedo,
                                  s.light);
  }

  std::vector<const char*> clip_names() const override {
    return {kSource, kMask, kAlbedo, kCalibration, kCalibrationMask, kPriorDepth, kOutput};
  }
};

}  // namespace

const EffectDefinition kShapeFromShadingDefinition{
    "Shape From Shading",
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
    },
    /*filter=*/true};

}  // namespace crease::ofx
