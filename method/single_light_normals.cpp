// SPDX-License-Identifier: Apache-2.0
#include "method/single_light_normals.h"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "io/camera_file.h"
#include "io/image_file.h"
#include "io/mesh_file.h"
#include "method/formula_refinement.h"
#include "method/light_choice.h"
#include "method/prior_shape.h"
#include "method/working_photo.h"
#include "nodes/error.h"
#include "nodes/mesh/depth_map.h"
#include "nodes/normals/shape_from_shading.h"

namespace crease {
namespace {

/// A photo as the nodes see it: scene-linear luminance in the working space.
struct Photo {
  std::string path;
  ImageHeader header;
  Image luminance;
};

Photo read_photo(const std::string& path, const std::string& colorspace,
                 const std::string& channels, std::optional<float> saturation) {
  ImageFile file = read_working_photo(path, colorspace, channels, saturation);
  Image grey = working_luminance(file.pixels);
  return {path, std::move(file.header), std::move(grey)};
}

// An albedo map: its colour's luminance in the working space, covering the photo.
Image read_albedo(const std::string& path, const Photo& photo) {
  Image albedo = working_luminance(read_working_photo(path, "", "", std::nullopt, false).pixels);
  if (!albedo.bounds().contains(photo.luminance.bounds()))
    throw_bad_input(fmt::format("{}: its pixels do not cover those of {}", path, photo.path));
  return albedo;
}

std::string range_text(const std::array<float, 2>& range) {
  return fmt::format("{:g},{:g}", range[0], range[1]);
}

// Imin and Imax (method/intensity_range_choice.h): from a calibration sphere; else the given
// range (auto: the subject's percentiles), with Imax from a calibration card if one is given.
ChosenIntensityRange intensity_range_of(const SingleLightRequest& r, const Photo& photo,
                                        const Image& mask, const Image& albedo,
                                        const Eigen::Vector3f& light) {
  IntensityRangeChoice choice;
  choice.given = r.range;
  std::optional<Photo> target;
  Image target_mask;
  if (!r.calibration.empty()) {
    target = read_photo(r.calibration, r.reading.colorspace, "", r.reading.saturation);
    if (!r.calibration_mask.empty())
      target_mask = read_photo_mask(r.calibration_mask, target->luminance.bounds(), target->path);
    choice.target = r.calibration_target;
    choice.target_luminance = target->luminance;
    choice.target_mask = target_mask;
  }
  choice.names = {photo.path,
                  r.calibration,
                  fmt::format("--range {}", r.range ? range_text(*r.range) : "auto"),
                  "drop --range",
                  "--calibration-mask",
                  r.reading.mask.empty() ? "the image" : "the mask " + r.reading.mask};
  return choose_intensity_range(choice, photo.luminance, mask, albedo, light);
}

void report(const std::function<void(const std::string&)>& hook, const std::string& what) {
  if (hook) hook(what);
}

}  // namespace

void check_single_light_request(const SingleLightRequest& r) {
  if (!r.light && r.reading.mask.empty())
    throw_bad_input("sfs: --estimate-light needs --mask (the subject's silhouette)");
  const std::string& prior = r.prior.empty() ? r.prior_depth : r.prior;
  const std::string prior_flag = r.prior.empty() ? "--prior-depth" : "--prior";
  if (!r.prior.empty() && !r.prior_depth.empty())
    throw_bad_input("sfs: --prior and --prior-depth exclude each other (one prior shape)");
  if (!prior.empty() && r.camera.empty())
    throw_bad_input(
        fmt::format("sfs: {} {} needs --camera (the photo's camera JSON)", prior_flag, prior));
  if (!prior.empty() && r.refine)
    throw_bad_input(
        fmt::format("sfs: {} and --refine exclude each other (both refine the shape)", prior_flag));
  if (r.silhouette && (!r.refine || r.reading.mask.empty()))
    throw_bad_input("sfs: --silhouette needs --refine and --mask (whose outline it describes)");
}

int single_light_steps(const SingleLightRequest& r) {
  const bool prior = !r.prior.empty() || !r.prior_depth.empty();
  return single_light_choice_steps(r) + (prior ? 2 : 1) + r.denoise.has_value() + r.refine;
}

std::string light_text(const Eigen::Vector3f& s) {
  return fmt::format("{:.6f},{:.6f},{:.6f}", s.x(), s.y(), s.z());
}

namespace {

/// What single_light_normals starts from: the photo, its mask and albedo read, the light and the
/// range chosen.
struct Prepared {
  Photo photo;
  Image mask, albedo;
  SingleLightChoice choice;
};

Prepared prepare(const SingleLightRequest& r, const SingleLightProgress& progress) {
  check_single_light_request(r);
  const std::string& input = r.photo;
  Prepared p{read_photo(input, r.reading.colorspace, r.reading.channels, r.reading.saturation),
             {},
             {},
             {}};
  const Photo& photo = p.photo;
  const Rect frame = photo.luminance.bounds();
  report(progress.step, fmt::format("read {}", input));
  if (!r.reading.mask.empty()) {
    p.mask = read_photo_mask(r.reading.mask, frame, input);
    report(progress.step, fmt::format("read mask {}", r.reading.mask));
  }
  if (!r.albedo.empty()) {
    p.albedo = read_albedo(r.albedo, photo);
    report(progress.step, fmt::format("read albedo {}", r.albedo));
  }

  SingleLightChoice& choice = p.choice;
  choice.light_given = r.light.has_value();
  if (r.light) {
    choice.light = *r.light;
  } else {
    choice.light = estimated_light(photo.luminance, p.mask, p.albedo,
                                   fmt::format("{} with mask {}", input, r.reading.mask));
    report(progress.step, fmt::format("estimated light {}", light_text(choice.light)));
  }

  const ChosenIntensityRange chosen = intensity_range_of(r, photo, p.mask, p.albedo, choice.light);
  choice.range = chosen.range;
  choice.range_source = chosen.source;
  report(progress.step, fmt::format("range Imin {:g} Imax {:g} ({})", choice.range.imin,
                                    choice.range.imax, chosen.source));
  return p;
}

}  // namespace

int single_light_choice_steps(const SingleLightRequest& r) {
  return 2 + !r.reading.mask.empty() + !r.albedo.empty() + !r.light;
}

SingleLightChoice single_light_choice(const SingleLightRequest& r,
                                      const SingleLightProgress& progress) {
  return prepare(r, progress).choice;
}

SingleLightResult single_light_normals(const SingleLightRequest& r,
                                       const SingleLightProgress& progress) {
  const Prepared prepared = prepare(r, progress);
  const std::string& input = r.photo;
  const std::string& prior = r.prior.empty() ? r.prior_depth : r.prior;
  const std::string prior_flag = r.prior.empty() ? "--prior-depth" : "--prior";
  const Photo& photo = prepared.photo;
  const Rect frame = photo.luminance.bounds();
  const Image& mask = prepared.mask;
  const Image& albedo = prepared.albedo;

  SingleLightResult result;
  result.light = prepared.choice.light;
  result.light_given = prepared.choice.light_given;
  result.range = prepared.choice.range;
  result.range_source = prepared.choice.range_source;
  const Eigen::Vector3f& light = result.light;
  const IntensityRange& range = result.range;

  Image normals(frame, 4);
  if (prior.empty()) {
    ShapeFromShadingOptions sfs;
    sfs.light = light;
    sfs.imin = range.imin;
    sfs.imax = range.imax;
    sfs.gradient.sigma = r.gradient_sigma;
    sfs.albedo = albedo;
    shape_from_shading(normals, photo.luminance, mask, frame, sfs);
    report(progress.step, "shape from shading");
  } else {
    const Camera camera = read_camera_file(r.camera);
    Image prior_depth;
    if (!r.prior.empty()) {
      prior_depth = Image(frame, 1);
      const MeshShading mesh(read_mesh_file(r.prior), r.prior);
      if (Rect::from_size(camera.width, camera.height) != frame)
        throw_bad_input(fmt::format("{}: its {}x{} image is not the {}x{} pixels of {}", r.camera,
                                    camera.width, camera.height, frame.width(), frame.height(),
                                    input));
      depth_map(prior_depth, DepthBuffer(mesh, camera), frame);
      report(progress.step, fmt::format("read {} and its depth in {}", r.prior, r.camera));
    } else {
      prior_depth = std::move(read_image(r.prior_depth).pixels);
      report(progress.step, fmt::format("read {}", r.prior_depth));
    }
    // The model has one albedo scale: an albedo map is divided out of the photo first.
    const Image shading = shading_of(photo.luminance, albedo);
    PriorShape settings;
    settings.albedo_sigma = r.albedo_sigma;
    settings.iterations = r.prior_iterations;
    settings.progress = [&](const PriorRefinementProgress& p) {
      report(progress.note,
             fmt::format("refine against {}: iteration {}, energy {:.6g}, brightness rms {:.4g}",
                         prior, p.iteration, p.energy, p.brightness_rms));
    };
    result.depth = Image(frame, 1);
    refine_prior_shape(
        normals, result.depth, shading, prior_depth, mask, camera, light, range, settings,
        fmt::format("sfs {} with {} {} seen by --camera {}", input, prior_flag, prior, r.camera));
    report(progress.step,
           fmt::format("refined against {} ({} iterations at most)", prior, r.prior_iterations));
  }

  if (r.refine) {
    // The refinement's model has one albedo: an albedo map is divided out of the photo first.
    const Image shading = shading_of(photo.luminance, albedo);
    FormulaRefinement settings;
    settings.iterations = r.refine_iterations;
    settings.silhouette = r.silhouette;
    settings.progress = [&](const SfsRefinementProgress& p) {
      report(progress.note,
             fmt::format("refine: level {} (1/{} resolution), iteration {}, energy {:.6g}", p.level,
                         1 << p.level, p.iteration, p.energy));
    };
    Image refined(frame, 4);
    refine_formula_normals(refined, normals, shading, mask, light, range, settings);
    normals = std::move(refined);
    report(progress.step,
           fmt::format("refine ({} iterations at the finest level at most)", r.refine_iterations));
  }

  if (r.denoise) {
    denoise_normals(normals, *r.denoise);
    report(progress.step, fmt::format("denoise spatial {:g} px, range {:g}°",
                                      r.denoise->spatial_sigma, r.denoise->range_sigma_deg));
  }
  result.normals = std::move(normals);
  result.photo_header = photo.header;
  return result;
}

}  // namespace crease
