// SPDX-License-Identifier: Apache-2.0
// `crease sfs IMAGE -o NORMALS (--light X,Y,Z | --estimate-light)`: normals from one photo under
// one directional light (the method's equations 1-2), with calibration, light estimation and
// denoising. The stages are separate functions, so further modes (several photos, refinement)
// are further calls in run_sfs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "io/camera_file.h"
#include "io/colour.h"
#include "io/data_image_file.h"
#include "io/image_file.h"
#include "io/light_file.h"
#include "io/mesh_file.h"
#include "io/text_list.h"
#include "method/intensity_range_choice.h"
#include "method/light_choice.h"
#include "method/normal_denoise.h"
#include "method/photometric_normals.h"
#include "method/prior_shape.h"
#include "method/setting_text.h"
#include "method/single_light_normals.h"
#include "method/working_photo.h"
#include "nodes/image/gradient.h"
#include "nodes/mesh/depth_map.h"
#include "nodes/normals/bilateral_normals.h"
#include "nodes/normals/photometric_stereo.h"
#include "nodes/normals/shape_from_shading.h"
#include "nodes/normals/shape_from_shading_refinement.h"

namespace crease {
namespace {

struct SfsOptions {
  std::vector<std::string> images;
  std::string output;
  std::string light;
  bool estimate_light = false;
  std::string mask;
  std::string range = "auto";
  std::string calibration, calibration_mask, calibration_target = "sphere";
  std::string albedo;
  std::string denoise;
  float gradient_sigma = 1.0f;
  std::optional<float> saturation;
  std::string colorspace, channels;
  bool refine = false;
  int refine_iterations = SfsRefinementOptions{}.iterations;
  bool silhouette = false;
  // Refinement against a prior shape seen by the photo's camera.
  std::string prior, prior_depth, camera, depth_output;
  int prior_iterations = PriorRefinementOptions{}.iterations;
  double albedo_sigma = PriorRefinementOptions{}.albedo_sigma;
  // Photometric stereo (several images).
  std::string lights, light_intensities, albedo_output;
};

std::vector<float> parse_numbers(const std::string& text, std::size_t count,
                                 const std::string& what, const char* form) {
  std::vector<float> values;
  for (const std::string_view field : split_list(text)) {
    const std::string part(field);
    try {
      std::size_t used = 0;
      values.push_back(std::stof(part, &used));
      if (part.find_first_not_of(" \t", used) != std::string::npos) throw std::invalid_argument("");
    } catch (const std::logic_error&) {
      throw_bad_input(fmt::format("{}: expected {}", what, form));
    }
  }
  if (values.size() != count) throw_bad_input(fmt::format("{}: expected {}", what, form));
  return values;
}

Eigen::Vector3f parse_light(const std::string& text) {
  const std::string what = fmt::format("--light {}", text);
  std::vector<float> v = parse_numbers(text, 3, what, "X,Y,Z (toward the light, camera space)");
  return given_light({v[0], v[1], v[2]}, what);
}

BilateralNormalsOptions denoise_options(const std::string& text) {
  const std::string what = fmt::format("--denoise {}", text);
  std::vector<float> v =
      parse_numbers(text, text.find(',') == std::string::npos ? 1 : 2, what,
                    "SPATIAL[,RANGE] (spatial sigma in pixels, range sigma in degrees)");
  BilateralNormalsOptions d;
  d.spatial_sigma = v[0];
  if (v.size() > 1) d.range_sigma_deg = v[1];
  return checked_denoise(d, what);
}

PhotoReading photo_reading(const SfsOptions& o) {
  return {o.colorspace, o.channels, o.saturation, o.mask};
}

// `crease sfs IMG1 IMG2 IMG3 ... --lights FILE`: photometric stereo, normals and albedo from
// photos under known lights (nodes/normals/photometric_stereo.h), colour kept in the working space.
void run_photometric_stereo(const SfsOptions& o, const CommandContext& context) {
  const std::size_t n = o.images.size();
  if (o.lights.empty())
    throw_bad_input(
        fmt::format("sfs: {} images need --lights FILE (one 'x y z [r g b]' line "
                    "per image) for photometric stereo",
                    n));
  require_photometric_count(n);
  if (!o.light.empty() || o.estimate_light || !o.calibration.empty() || !o.albedo.empty() ||
      o.range != "auto" || o.refine || !o.prior.empty() || !o.prior_depth.empty())
    throw_bad_input(
        "sfs: --light, --estimate-light, --range, --calibration, --albedo, --refine and --prior "
        "are for one image; photometric stereo takes its lights from --lights");
  require_exr_output(o.output, "normal maps");
  PhotometricRequest r;
  r.photos = o.images;
  r.lights = read_light_file(o.lights);
  if (!o.light_intensities.empty()) read_light_intensities(o.light_intensities, r.lights);
  r.lights_name = o.lights;
  r.reading = photo_reading(o);
  if (!o.denoise.empty()) r.denoise = denoise_options(o.denoise);

  std::vector<std::filesystem::path> inputs(o.images.begin(), o.images.end());
  for (const std::string* extra : {&o.lights, &o.light_intensities, &o.mask})
    if (!extra->empty()) inputs.emplace_back(*extra);
  AtomicOutput out(o.output, inputs);
  std::optional<AtomicOutput> albedo_out;
  if (!o.albedo_output.empty()) albedo_out.emplace(o.albedo_output, inputs);
  out.hold();  // the normals and the albedo appear together or not at all
  if (albedo_out) albedo_out->hold();
  const ColourConfig& config = ColourConfig::current();
  Progress progress("sfs", photometric_steps(r) + 1 + albedo_out.has_value(), context.quiet);
  const PhotometricResult result =
      photometric_normals(r, [&](const std::string& what) { progress.step(what); });

  ImageHeader header =
      derived_header(result.photo_header, {"R", "G", "B", "A"}, config.data_space());
  header.metadata.attribute("crease:lights", o.lights);
  WriteOptions write;
  write.command = context.command_line;
  if (albedo_out) {
    write_image(*albedo_out, result.albedo,
                derived_header(result.photo_header, {"R", "G", "B"}, config.working_space()),
                write);
    progress.step(fmt::format("wrote {}", o.albedo_output));
  }
  write_image(out, result.normals, header, write);
  out.release();
  if (albedo_out) albedo_out->release();
  progress.step(fmt::format("wrote {}", o.output));
}

void run_sfs(const SfsOptions& o, const CommandContext& context) {
  if (o.images.size() > 1 || !o.lights.empty()) return run_photometric_stereo(o, context);
  if (o.images.size() != 1)
    throw_bad_input(fmt::format(
        "sfs: single-light shape from shading takes one image; {} were given", o.images.size()));
  if (o.light.empty() && !o.estimate_light)
    throw_bad_input("sfs: give the light (--light X,Y,Z) or --estimate-light");
  if (!o.light.empty() && o.estimate_light)
    throw_bad_input("sfs: --light and --estimate-light exclude each other");
  SingleLightRequest r;
  r.photo = o.images.front();
  r.reading = photo_reading(o);
  r.albedo = o.albedo;
  if (!o.light.empty()) r.light = parse_light(o.light);
  if (o.range != "auto") {
    const std::vector<float> v =
        parse_numbers(o.range, 2, fmt::format("--range {}", o.range), "auto or IMIN,IMAX");
    r.range = std::array<float, 2>{v[0], v[1]};
  }
  r.calibration = o.calibration;
  r.calibration_mask = o.calibration_mask;
  r.calibration_target =
      o.calibration_target == "sphere" ? CalibrationTarget::Sphere : CalibrationTarget::Card;
  r.gradient_sigma = o.gradient_sigma;
  if (!o.denoise.empty()) r.denoise = denoise_options(o.denoise);
  r.refine = o.refine;
  r.refine_iterations = o.refine_iterations;
  r.silhouette = o.silhouette;
  r.prior = o.prior;
  r.prior_depth = o.prior_depth;
  r.camera = o.camera;
  r.prior_iterations = o.prior_iterations;
  r.albedo_sigma = o.albedo_sigma;
  check_single_light_request(r);
  require_exr_output(o.output, "normal maps");
  if (!o.depth_output.empty()) require_exr_output(o.depth_output, "depth maps");

  std::vector<std::filesystem::path> inputs{r.photo};
  for (const std::string* extra : {&o.mask, &o.albedo, &o.calibration, &o.calibration_mask,
                                   &o.prior, &o.prior_depth, &o.camera})
    if (!extra->empty()) inputs.emplace_back(*extra);
  AtomicOutput out(o.output, inputs);
  std::optional<AtomicOutput> depth_out;
  if (!o.depth_output.empty()) depth_out.emplace(o.depth_output, inputs);
  out.hold();  // the normals and the depth appear together or not at all
  if (depth_out) depth_out->hold();
  const ColourConfig& config = ColourConfig::current();
  Progress progress("sfs", single_light_steps(r) + 1 + depth_out.has_value(), context.quiet);
  const SingleLightResult result =
      single_light_normals(r, {[&](const std::string& what) { progress.step(what); },
                               [&](const std::string& what) { progress.note(what); }});
  if (!result.light_given)
    fmt::print(stderr, "sfs: estimated light {} ({:.1f}° from the view axis)\n",
               light_text(result.light),
               std::acos(std::clamp(result.light.z(), -1.0f, 1.0f)) * 180 / std::numbers::pi);

  WriteOptions write;
  write.command = context.command_line;
  if (depth_out) {
    if (result.depth.empty())
      throw_bad_input("sfs: --depth-output is for --prior or --prior-depth");
    write_image(*depth_out, result.depth,
                derived_header(result.photo_header, {"Z"}, config.data_space()), write);
    progress.step(fmt::format("wrote {}", o.depth_output));
  }
  ImageHeader header =
      derived_header(result.photo_header, {"R", "G", "B", "A"}, config.data_space());
  header.metadata.attribute("crease:light", light_text(result.light));
  header.metadata.attribute("crease:light_source", result.light_given ? "given" : "estimated");
  header.metadata.attribute("crease:range",
                            fmt::format("{:g},{:g}", result.range.imin, result.range.imax));
  write_image(out, result.normals, header, write);
  out.release();
  if (depth_out) depth_out->release();
  progress.step(fmt::format("wrote {}", o.output));
}

}  // namespace

void add_sfs_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<SfsOptions>();
  CLI::App* sub = app.add_subcommand(
      "sfs",
      "Shape from shading: normals (RGBA float EXR, camera space x right, y up, z toward the "
      "camera; A = validity) from one photo under one directional light");
  sub->add_option("images", o->images,
                  "The photo; or three or more photos with --lights (photometric stereo)")
      ->required();
  sub->add_option("-o,--output", o->output, "Output normal map (.exr)")->required();
  sub->add_option("--light", o->light, std::string(setting_text::kLight) + "; given as X,Y,Z");
  sub->add_flag("--estimate-light", o->estimate_light,
                std::string(setting_text::kEstimateLight) +
                    "; the mask is --mask; printed and stamped as crease:light");
  sub->add_option("--mask", o->mask, "Subject mask (channel 0 > 0.5), covering the photo");
  sub->add_option(
         "--range", o->range,
         fmt::format("IMIN,IMAX: {} and {} ({}); {}", setting_text::kImin, setting_text::kImax,
                     setting_text::kIntensity, setting_text::kAutoRange))
      ->capture_default_str();
  sub->add_option(
      "--calibration", o->calibration,
      std::string("Photo of ") + setting_text::kCalibration + "; the mask is --calibration-mask");
  sub->add_option("--calibration-mask", o->calibration_mask,
                  "Mask of the calibration target (required for a sphere)")
      ->needs("--calibration");
  sub->add_option("--calibration-target", o->calibration_target, "What --calibration shows")
      ->check(CLI::IsMember({"sphere", "card"}))
      ->capture_default_str()
      ->needs("--calibration");
  sub->add_option("--albedo", o->albedo,
                  "Albedo map (relative to the calibration), divided out before shading");
  sub->add_option("--denoise", o->denoise,
                  fmt::format("{}: SPATIAL[,RANGE] ({}; {}, default {:g})", setting_text::kDenoise,
                              setting_text::kDenoiseSpatial, setting_text::kDenoiseRange,
                              BilateralNormalsOptions{}.range_sigma_deg));
  sub->add_option("--gradient-sigma", o->gradient_sigma, setting_text::kGradientSigma)
      ->check(in_range(0.0f, kMaxGradientSigma))
      ->capture_default_str();
  sub->add_option("--saturation", o->saturation, setting_text::kSaturation);
  sub->add_option("--colorspace", o->colorspace,
                  "Colour space of the photo (default: as declared; untagged float is ACEScg, "
                  "untagged 8/16-bit is sRGB texture)");
  sub->add_option("--channels", o->channels, "Channels or layer of the photo to read");
  sub->add_flag("--refine", o->refine, setting_text::kRefine);
  sub->add_option("--refine-iterations", o->refine_iterations, setting_text::kRefineIterations)
      ->check(kPositive)
      ->capture_default_str()
      ->needs("--refine");
  sub->add_flag("--silhouette", o->silhouette,
                fmt::format("{} (with --refine and --mask)", setting_text::kSilhouette));
  sub->add_option("--prior", o->prior,
                  fmt::format("A prior mesh (OBJ with UVs, e.g. the face fitted to the "
                              "expression's markers) as --camera sees it: {}",
                              setting_text::kPriorDepth));
  sub->add_option("--prior-depth", o->prior_depth,
                  "As --prior, from the prior's depth already rendered: channel 0 of an image "
                  "covering the photo (e.g. --depth-output, or a render's Z)");
  sub->add_option("--camera", o->camera,
                  std::string(setting_text::kPriorCamera) + "; for --prior or --prior-depth");
  sub->add_option("--prior-iterations", o->prior_iterations, setting_text::kPriorIterations)
      ->check(in_range(1, 1000))
      ->capture_default_str();
  sub->add_option("--albedo-sigma", o->albedo_sigma, setting_text::kAlbedoSigma)
      ->check(in_range(0.0, 30.0))
      ->capture_default_str();
  sub->add_option("--depth-output", o->depth_output,
                  "Also write the refined depth (camera z, the mesh's units; EXR)");
  sub->add_option("--lights", o->lights,
                  "Photometric stereo: a file with one 'x y z [r g b]' line per image (direction "
                  "toward the light, camera space; optional RGB intensity)");
  sub->add_option("--light-intensities", o->light_intensities,
                  "Photometric stereo: RGB intensities, one 'r g b' line per image, when kept "
                  "apart from the directions (as DiLiGenT does)")
      ->needs("--lights");
  sub->add_option("--albedo-output", o->albedo_output,
                  std::string("Photometric stereo: also write ") + setting_text::kAlbedoOutput)
      ->needs("--lights");
  sub->callback([o, sub, &context] {
    // The refinement's own options mean nothing without a prior.
    if (o->prior.empty() && o->prior_depth.empty())
      for (const char* flag :
           {"--camera", "--prior-iterations", "--albedo-sigma", "--depth-output"})
        if (sub->count(flag) > 0)
          throw_bad_input(fmt::format("sfs: {} is for --prior or --prior-depth", flag));
    run_sfs(*o, context);
  });
}

}  // namespace crease
