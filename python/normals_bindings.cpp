// SPDX-License-Identifier: Apache-2.0
// crease.sfs: normals from one photo under one light, as `crease sfs PHOTO` makes them
// (method/single_light_normals.h): the formula, the refinement, the refinement against a prior
// shape, a given or an estimated light.
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <tuple>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "method/light_choice.h"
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

void require_in(double value, double lo, double hi, const char* what) {
  if (!(value >= lo && value <= hi))
    throw_bad_input(fmt::format("{}: expected {} to {}, got {}", what, lo, hi, value));
}

py::dict sfs(const fs::path& photo, const std::optional<std::array<float, 3>>& light,
             const std::optional<fs::path>& mask, const std::optional<std::array<float, 2>>& range,
             const std::optional<fs::path>& calibration,
             const std::optional<fs::path>& calibration_mask, const std::string& calibration_target,
             const std::optional<fs::path>& albedo,
             const std::optional<std::array<float, 2>>& denoise, float gradient_sigma,
             std::optional<float> saturation, const std::string& colorspace,
             const std::string& channels, bool refine, int refine_iterations,
             const std::optional<fs::path>& prior, const std::optional<fs::path>& prior_depth,
             const std::optional<fs::path>& camera, int prior_iterations, double albedo_sigma,
             const py::object& progress) {
  SingleLightRequest r;
  r.photo = photo.string();
  r.colorspace = colorspace;
  r.channels = channels;
  r.saturation = saturation;
  r.mask = path_text(mask);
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
  require_in(gradient_sigma, 0, kMaxGradientSigma, "gradient_sigma");
  r.gradient_sigma = gradient_sigma;
  if (denoise) {
    BilateralNormalsOptions d;
    d.spatial_sigma = (*denoise)[0];
    d.range_sigma_deg = (*denoise)[1];
    r.denoise =
        checked_denoise(d, fmt::format("denoise ({:g}, {:g})", d.spatial_sigma, d.range_sigma_deg));
  }
  if (refine_iterations < 1) throw_bad_input("refine_iterations: expected at least 1");
  r.refine = refine;
  r.refine_iterations = refine_iterations;
  r.prior = path_text(prior);
  r.prior_depth = path_text(prior_depth);
  r.camera = path_text(camera);
  require_in(prior_iterations, 1, 1000, "prior_iterations");
  require_in(albedo_sigma, 0, 30, "albedo_sigma");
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
  d["light"] = py::make_tuple(result.light.x(), result.light.y(), result.light.z());
  d["light_source"] = result.light_given ? "given" : "estimated";
  d["range"] = py::make_tuple(result.range.imin, result.range.imax);
  d["range_source"] = result.range_source;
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
        py::arg("prior") = std::nullopt, py::arg("prior_depth") = std::nullopt,
        py::arg("camera") = std::nullopt, py::arg("prior_iterations") = defaults.prior_iterations,
        py::arg("albedo_sigma") = defaults.albedo_sigma, py::arg("progress") = py::none(),
        R"(Normals from one photo under one directional light, as crease sfs PHOTO makes them.

light: (x, y, z) toward the light, camera space; None estimates it from the photo inside
mask (the subject's silhouette file, channel 0 > 0.5). range: (Imin, Imax); None takes it from
calibration (a photo of a matte sphere, with calibration_mask, or of a grey card:
calibration_target "card"), else from the subject's percentiles. albedo: a map divided out
first. denoise: (spatial σ px, range σ degrees) of the edge-preserving filter.
gradient_sigma: the image gradient's σ in pixels. saturation, colorspace, channels: how the
photo is read. refine: refine the formula's normals (refine_iterations at the finest level).
prior (a mesh OBJ) or prior_depth (its depth rendered), with camera (the photo's camera JSON):
refine that shape against the photo instead (prior_iterations, albedo_sigma). progress:
called with each stage's and iteration's description; it may raise to stop.

Returns a dict: "normals" (height, width, 4: xyz, validity), "depth" (with a prior: the
refined camera z, else None), "light", "light_source" ("given" or "estimated"), "range"
(Imin, Imax) and "range_source". The GIL is released; Ctrl-C stops it at the next report.)");
}

}  // namespace crease::python
