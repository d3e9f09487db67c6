// SPDX-License-Identifier: Apache-2.0
// crease.sfs, crease.estimate_light and crease.photometric_stereo: normals from one photo under
// one light, as `crease sfs PHOTO` makes them (method/single_light_normals.h: the formula, the
// refinement, the refinement against a prior shape, a given or an estimated light), that light
// and intensity range alone, and normals from three or more photos under known lights, as
// `crease sfs PHOTOS --lights FILE` makes them (method/photometric_normals.h).
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "io/light_file.h"
#include "method/light_choice.h"
#include "method/normal_denoise.h"
#include "method/photometric_normals.h"
#include "method/single_light_normals.h"
#include "nodes/error.h"
#include "nodes/image/gradient.h"
#include "python/bindings.h"
#include "python/image_arrays.h"
#include "python/progress_callback.h"
#include "python/python_values.h"

namespace crease::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

std::string path_text(const std::optional<fs::path>& path) {
  return path ? path->string() : std::string();
}

std::optional<BilateralNormalsOptions> denoise_of(const std::optional<std::array<float, 2>>& d) {
  if (!d) return std::nullopt;
  BilateralNormalsOptions o;
  o.spatial_sigma = (*d)[0];
  o.range_sigma_deg = (*d)[1];
  return checked_denoise(o,
                         fmt::format("denoise ({:g}, {:g})", o.spatial_sigma, o.range_sigma_deg));
}

/// The request's photo, light and intensity range, as sfs and estimate_light take them.
SingleLightRequest light_request(
    const fs::path& photo, const std::optional<std::array<float, 3>>& light,
    const std::optional<fs::path>& mask, const std::optional<std::array<float, 2>>& range,
    const std::optional<fs::path>& calibration, const std::optional<fs::path>& calibration_mask,
    const std::string& calibration_target, const std::optional<fs::path>& albedo,
    std::optional<float> saturation, const std::string& colorspace, const std::string& channels) {
  SingleLightRequest r;
  r.photo = photo.string();
  r.reading = {colorspace, channels, saturation, path_text(mask)};
  r.albedo = path_text(albedo);
  if (light) r.light = given_light({(*light)[0], (*light)[1], (*light)[2]}, "light");
  r.range = range;
  r.calibration = path_text(calibration);
  r.calibration_mask = path_text(calibration_mask);
  if (calibration_target != "sphere" && calibration_target != "card")
    throw_bad_input(fmt::format("calibration_target: expected \"sphere\" or \"card\", got \"{}\"",
                                calibration_target));
  if (!r.calibration_mask.empty() && r.calibration.empty())
    throw_bad_input("calibration_mask is the mask of calibration=; give the calibration photo");
  r.calibration_target =
      calibration_target == "sphere" ? CalibrationTarget::Sphere : CalibrationTarget::Card;
  return r;
}

/// The light and the range as the results of sfs and estimate_light give them.
void put_choice(py::dict& d, const Eigen::Vector3f& light, bool light_given,
                const IntensityRange& range, const std::string& range_source) {
  d["light"] = py::make_tuple(light.x(), light.y(), light.z());
  d["light_source"] = light_given ? "given" : "estimated";
  d["range"] = py::make_tuple(range.imin, range.imax);
  d["range_source"] = range_source;
}

py::dict estimate(const fs::path& photo, const std::optional<fs::path>& mask,
                  const std::optional<std::array<float, 2>>& range,
                  const std::optional<fs::path>& calibration,
                  const std::optional<fs::path>& calibration_mask,
                  const std::string& calibration_target, const std::optional<fs::path>& albedo,
                  std::optional<float> saturation, const std::string& colorspace,
                  const std::string& channels, const py::object& progress) {
  const SingleLightRequest r =
      light_request(photo, std::nullopt, mask, range, calibration, calibration_mask,
                    calibration_target, albedo, saturation, colorspace, channels);
  check_single_light_request(r);
  const ProgressCallback report(progress);
  SingleLightChoice choice;
  {
    py::gil_scoped_release release;
    const auto message = [&](const std::string& what) { report.message(what); };
    choice = single_light_choice(r, {message, message});
  }
  py::dict d;
  put_choice(d, choice.light, choice.light_given, choice.range, choice.range_source);
  return d;
}

py::dict sfs(const fs::path& photo, const std::optional<std::array<float, 3>>& light,
             const std::optional<fs::path>& mask, const std::optional<std::array<float, 2>>& range,
             const std::optional<fs::path>& calibration,
             const std::optional<fs::path>& calibration_mask, const std::string& calibration_target,
             const std::optional<fs::path>& albedo,
             const std::optional<std::array<float, 2>>& denoise, float gradient_sigma,
             std::optional<float> saturation, const std::string& colorspace,
             const std::string& channels, bool refine, int refine_iterations, bool silhouette,
             const std::optional<fs::path>& prior, const std::optional<fs::path>& prior_depth,
             const std::optional<fs::path>& camera, int prior_iterations, double albedo_sigma,
             const py::object& progress) {
  SingleLightRequest r =
      light_request(photo, light, mask, range, calibration, calibration_mask, calibration_target,
                    albedo, saturation, colorspace, channels);
  require_in<double>(gradient_sigma, 0, kMaxGradientSigma, "gradient_sigma");
  r.gradient_sigma = gradient_sigma;
  r.denoise = denoise_of(denoise);
  if (refine_iterations < 1) throw_bad_input("refine_iterations: expected at least 1");
  r.refine = refine;
  r.refine_iterations = refine_iterations;
  r.silhouette = silhouette;
  r.prior = path_text(prior);
  r.prior_depth = path_text(prior_depth);
  r.camera = path_text(camera);
  require_in<double>(prior_iterations, 1, 1000, "prior_iterations");
  require_in<double>(albedo_sigma, 0, 30, "albedo_sigma");
  r.prior_iterations = prior_iterations;
  r.albedo_sigma = albedo_sigma;
  check_single_light_request(r);

  const ProgressCallback report(progress);
  SingleLightResult result;
  {
    py::gil_scoped_release release;
    const auto message = [&](const std::string& what) { report.message(what); };
    result = single_light_normals(r, {message, message});
  }
  py::dict d;
  d["normals"] = image_array(std::move(result.normals));
  d["depth"] = result.depth.empty() ? py::object(py::none())
                                    : py::object(image_array(std::move(result.depth)));
  put_choice(d, result.light, result.light_given, result.range, result.range_source);
  return d;
}

/// Lights as a lights file's path (io/light_file.h) or a list of (x, y, z) or (x, y, z, r, g, b),
/// direction toward the light and RGB intensity.
std::vector<PhotometricLight> lights_of(const py::handle& value, std::string& name) {
  if (is_path(value)) {
    name = path_of(value).string();
    return read_light_file(path_of(value));
  }
  name = "lights";
  std::vector<PhotometricLight> lights;
  std::vector<std::vector<float>> rows;
  try {
    rows = value.cast<std::vector<std::vector<float>>>();
  } catch (const py::cast_error&) {
    throw_bad_input("lights: expected a lights file's path or a list of (x, y, z[, r, g, b])");
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::vector<float>& v = rows[i];
    if (v.size() != 3 && v.size() != 6)
      throw_bad_input(
          fmt::format("lights[{}]: expected (x, y, z) or (x, y, z, r, g, b), got {} "
                      "numbers",
                      i, v.size()));
    PhotometricLight light;
    light.direction = {v[0], v[1], v[2]};
    if (v.size() == 6) light.intensity = {v[3], v[4], v[5]};
    lights.push_back(light);
  }
  return lights;
}

py::dict photometric(const std::vector<fs::path>& photos, const py::handle& lights,
                     const py::handle& light_intensities, const std::optional<fs::path>& mask,
                     const std::optional<std::array<float, 2>>& denoise,
                     const std::string& colorspace, const std::string& channels,
                     std::optional<float> saturation, const py::object& progress) {
  PhotometricRequest r;
  for (const fs::path& p : photos) r.photos.push_back(p.string());
  r.lights = lights_of(lights, r.lights_name);
  if (!light_intensities.is_none()) {
    if (is_path(light_intensities)) {
      read_light_intensities(path_of(light_intensities), r.lights);
    } else {
      std::vector<std::array<float, 3>> rgb;
      try {
        rgb = light_intensities.cast<std::vector<std::array<float, 3>>>();
      } catch (const py::cast_error&) {
        throw_bad_input("light_intensities: expected a file's path or a list of (r, g, b)");
      }
      if (rgb.size() != r.lights.size())
        throw_bad_input(
            fmt::format("light_intensities: {} for {} lights", rgb.size(), r.lights.size()));
      for (std::size_t i = 0; i < rgb.size(); ++i)
        r.lights[i].intensity = {rgb[i][0], rgb[i][1], rgb[i][2]};
    }
  }
  r.reading = {colorspace, channels, saturation, path_text(mask)};
  r.denoise = denoise_of(denoise);
  const ProgressCallback report(progress);
  PhotometricResult result;
  {
    py::gil_scoped_release release;
    result = photometric_normals(r, [&](const std::string& what) { report.message(what); });
  }
  py::dict d;
  d["normals"] = image_array(std::move(result.normals));
  d["albedo"] = image_array(std::move(result.albedo));
  return d;
}

}  // namespace

void bind_normals(py::module_& m) {
  const SingleLightRequest defaults;
  m.def("sfs", &sfs, py::arg("photo"), py::kw_only(), py::arg("light") = std::nullopt,
        py::arg("mask") = std::nullopt, py::arg("range") = std::nullopt,
        py::arg("calibration") = std::nullopt, py::arg("calibration_mask") = std::nullopt,
        py::arg("calibration_target") = "sphere", py::arg("albedo") = std::nullopt,
        py::arg("denoise") = std::nullopt, py::arg("gradient_sigma") = defaults.gradient_sigma,
        py::arg("saturation") = std::nullopt, py::arg("colorspace") = "", py::arg("channels") = "",
        py::arg("refine") = false, py::arg("refine_iterations") = defaults.refine_iterations,
        py::arg("silhouette") = false, py::arg("prior") = std::nullopt,
        py::arg("prior_depth") = std::nullopt, py::arg("camera") = std::nullopt,
        py::arg("prior_iterations") = defaults.prior_iterations,
        py::arg("albedo_sigma") = defaults.albedo_sigma, py::arg("progress") = py::none(),
        R"(Normals from one photo under one directional light, as crease sfs PHOTO makes them.

light: (x, y, z) toward the light, camera space; None estimates it from the photo inside
mask (the subject's silhouette file, channel 0 > 0.5). range: (Imin, Imax); None takes it from
calibration (a photo of a matte sphere, with calibration_mask, or of a grey card:
calibration_target "card"), else from the subject's percentiles. albedo: a map divided out
first. denoise: (spatial σ px, range σ degrees) of the edge-preserving filter.
gradient_sigma: the image gradient's σ in pixels. saturation, colorspace, channels: how the
photo is read. refine: refine the formula's normals (refine_iterations at the finest level);
silhouette: mask's outline is the subject's occluding contour (the whole object against a
background), which the refinement then turns away from the camera.
prior (a mesh OBJ) or prior_depth (its depth rendered), with camera (the photo's camera JSON):
refine that shape against the photo instead (prior_iterations, albedo_sigma). progress:
called with each stage's and iteration's description; it may raise to stop.

Returns a dict: "normals" (height, width, 4: xyz, validity), "depth" (with a prior: the
refined camera z, else None), "light", "light_source" ("given" or "estimated"), "range"
(Imin, Imax) and "range_source". The GIL is released; Ctrl-C stops it at the next report.)");

  m.def("estimate_light", &estimate, py::arg("photo"), py::kw_only(),
        py::arg("mask") = std::nullopt, py::arg("range") = std::nullopt,
        py::arg("calibration") = std::nullopt, py::arg("calibration_mask") = std::nullopt,
        py::arg("calibration_target") = "sphere", py::arg("albedo") = std::nullopt,
        py::arg("saturation") = std::nullopt, py::arg("colorspace") = "", py::arg("channels") = "",
        py::arg("progress") = py::none(),
        R"(The light of one photo, estimated as crease sfs PHOTO --estimate-light estimates it,
with the intensity range sfs would shade with.

mask: the subject's silhouette file (channel 0 > 0.5), which the estimate needs. range,
calibration, calibration_mask, calibration_target, albedo, saturation, colorspace, channels:
as sfs's. progress: called with each stage's description; it may raise to stop.

Returns a dict: "light" (x, y, z) unit, camera space (x right, y up, z toward the camera),
toward the light; "light_source" ("estimated"); "range" (Imin, Imax) and "range_source", as
sfs returns them. The GIL is released; Ctrl-C stops it at the next report.)");

  m.def("photometric_stereo", &photometric, py::arg("photos"), py::arg("lights"), py::kw_only(),
        py::arg("light_intensities") = py::none(), py::arg("mask") = std::nullopt,
        py::arg("denoise") = std::nullopt, py::arg("colorspace") = "", py::arg("channels") = "",
        py::arg("saturation") = std::nullopt, py::arg("progress") = py::none(),
        R"(Normals and albedo from three or more photos under known lights, as crease sfs
PHOTOS --lights FILE makes them.

lights: a lights file (one "x y z [r g b]" line per photo) or a list of (x, y, z) or (x, y, z,
r, g, b): toward the light, camera space, and its RGB intensity. light_intensities: RGB
intensities kept apart (a file of "r g b" lines, as DiLiGenT has, or a list). mask, denoise,
colorspace, channels, saturation: as sfs's. progress: called with each stage's description.

Returns a dict: "normals" (height, width, 4: xyz, validity) and "albedo" (height, width, 3, the
photos' working colour space). The GIL is released.)");
}

}  // namespace crease::python
