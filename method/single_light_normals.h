// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "io/image_file.h"
#include "method/intensity_range_choice.h"
#include "method/normal_denoise.h"
#include "method/working_photo.h"
#include "nodes/image/image.h"
#include "nodes/normals/bilateral_normals.h"
#include "nodes/normals/intensity_range.h"
#include "nodes/normals/prior_refinement.h"
#include "nodes/normals/shape_from_shading_refinement.h"

namespace crease {

/// Normals from one photo under one directional light, as `crease sfs PHOTO` makes them: what the
/// command does between parsing its options and writing its outputs, and what the Python
/// package's crease.sfs runs. Files are paths, as the command's options give them; messages
/// name them and the command's options.
struct SingleLightRequest {
  std::string photo;
  PhotoReading reading;  ///< the photo's; its colour space is also the calibration's
  std::string albedo;    ///< an albedo map divided out before shading; optional
  /// Toward the light, camera space, as given_light returns it (the caller checks it, naming it
  /// as its user gave it); nullopt: estimated from the photo inside `mask` (estimated_light).
  std::optional<Eigen::Vector3f> light;
  /// IMIN, IMAX as given; nullopt: from `calibration`, else the subject's percentiles.
  std::optional<std::array<float, 2>> range;
  std::string calibration, calibration_mask;
  CalibrationTarget calibration_target = CalibrationTarget::Sphere;
  float gradient_sigma =
      1.0f;  ///< the derivative of Gaussian's σ in pixels, 0 to kMaxGradientSigma
  std::optional<BilateralNormalsOptions> denoise;  ///< checked by checked_denoise (the caller's)
  bool refine = false;                             ///< refine_shape_from_shading after the formula
  int refine_iterations = SfsRefinementOptions{}.iterations;
  /// The mask's outline is the subject's occluding contour (the whole object against a
  /// background): the refinement's contour term (SfsRefinementOptions::contour). Needs `refine`
  /// and a mask.
  bool silhouette = false;
  /// The shape to refine against instead of the formula: a mesh seen by `camera`, or its depth
  /// already rendered (channel 0 covering the photo); at most one of the two, with `camera`.
  std::string prior, prior_depth, camera;
  int prior_iterations = PriorRefinementOptions{}.iterations;
  double albedo_sigma = PriorRefinementOptions{}.albedo_sigma;
};

struct SingleLightResult {
  ImageHeader photo_header;  ///< the photo's, for the outputs' windows and metadata
  Image normals;             ///< four channels: camera-space xyz, validity
  Image depth;               ///< with a prior: the refined depth (camera z, the mesh's units)
  Eigen::Vector3f light;
  bool light_given = true;  ///< false: estimated
  IntensityRange range;
  std::string range_source;  ///< how the range was chosen (choose_intensity_range's words)
};

/// What single_light_normals reports as it goes: `step` after each stage (the photo read, the
/// light estimated, the formula...; single_light_steps counts them) and `note` within a long
/// one (the refinements' iterations). Either may be empty.
struct SingleLightProgress {
  std::function<void(const std::string&)> step, note;
};

/// Throws BadInput for a request whose parts exclude or need each other: an estimated light
/// without a mask, both priors, a prior without a camera or with `refine`.
void check_single_light_request(const SingleLightRequest& request);

/// How many steps single_light_normals reports for `request`.
int single_light_steps(const SingleLightRequest& request);

/// The light and the intensity range single_light_normals shades with, chosen as it chooses them
/// and with the same reports: the photo, its mask and its albedo read, the light estimated
/// (estimated_light) unless the request gives it, the range from the request's range,
/// calibration or the subject's percentiles (choose_intensity_range). The light is camera space
/// (x right, y up, z toward the camera), from the surface toward the light; the range is in the
/// working space's luminance. Throws as single_light_normals does; the request's shape options
/// (refine, prior, denoise) are checked and otherwise unused.
struct SingleLightChoice {
  Eigen::Vector3f light = Eigen::Vector3f::Zero();
  bool light_given = true;  ///< false: estimated
  IntensityRange range;
  std::string range_source;  ///< choose_intensity_range's words
};
SingleLightChoice single_light_choice(const SingleLightRequest& request,
                                      const SingleLightProgress& progress = {});

/// How many steps single_light_choice reports for `request`.
int single_light_choice_steps(const SingleLightRequest& request);

/// The normals (and, with a prior, the depth). Throws what the readers and the nodes throw:
/// BadInput naming the file and the option for anything wrong with the inputs.
SingleLightResult single_light_normals(const SingleLightRequest& request,
                                       const SingleLightProgress& progress = {});

/// "x,y,z" with six decimals: how a light is printed and stamped (crease:light).
std::string light_text(const Eigen::Vector3f& light);

}  // namespace crease
