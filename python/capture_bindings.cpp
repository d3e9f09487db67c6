// SPDX-License-Identifier: Apache-2.0
// crease.detect_markers and crease.triangulate: coloured dot markers found in photos and named
// after a layout, as `crease markers detect` finds them (method/marker_detection.h), and two
// views' 2D markers placed in 3D, as `crease triangulate` places them (method/stereo_markers.h).
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "io/camera_file.h"
#include "io/triangulation_report.h"
#include "method/marker_detection.h"
#include "method/stereo_markers.h"
#include "nodes/error.h"
#include "python/bindings.h"
#include "python/progress_callback.h"
#include "python/python_values.h"

namespace crease::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

/// A markers argument: its file's path, or `role` for a dict; `markers` its contents.
std::string markers_name(const py::handle& value, const std::string& role) {
  return is_path(value) ? path_of(value).string() : role;
}

py::dict detected_dict(const DetectedMarkers& d) {
  py::dict r;
  r["markers"] = markers_dict(d.named.named);
  r["names"] = d.named.named.names;
  r["positions"] = markers_array(d.named.named);
  r["not_found"] = d.named.unmatched;
  r["extra"] = d.named.extra;
  r["rms_px"] = d.named.rms_residual;
  return r;
}

py::object detect(const py::handle& photos, const py::handle& layout,
                  const std::array<float, 3>& color, float threshold, int min_area, int max_area,
                  double min_roundness, int margin, double gate, double max_rotation,
                  const std::string& colorspace, const py::object& progress) {
  MarkerDetectionOptions o;
  o.colorspace = colorspace;
  o.colour = color;
  o.blobs.threshold = threshold;
  o.blobs.min_area = min_area;
  o.blobs.max_area = max_area;
  o.blobs.min_roundness = min_roundness;
  o.blobs.margin = margin;
  o.naming.gate = gate;
  o.naming.max_rotation_deg = max_rotation;
  require_in(min_area, 1, std::numeric_limits<int>::max(), "min_area");
  require_in(max_area, 1, std::numeric_limits<int>::max(), "max_area");
  require_in(min_roundness, 0.0, 1.0, "min_roundness");
  require_in(margin, 0, std::numeric_limits<int>::max(), "margin");
  require_in(gate, 0.0, 0.5, "gate");
  require_in(max_rotation, 0.0, std::numeric_limits<double>::max(), "max_rotation");
  for (float c : color)
    if (!std::isfinite(c)) throw_bad_input("color: expected three finite numbers");
  if (!std::isfinite(threshold)) throw_bad_input("threshold: expected a finite number");

  const bool sequence = !is_path(photos);
  std::vector<std::string> paths;
  if (sequence) {
    try {
      for (const fs::path& p : photos.cast<std::vector<fs::path>>()) paths.push_back(p.string());
    } catch (const py::cast_error&) {
      throw_bad_input("photos: expected a photo's path or a list of them");
    }
    if (paths.empty()) throw_bad_input("photos: no photos");
  } else {
    paths.push_back(path_of(photos).string());
  }
  MarkerTracker tracker(markers_value(layout, "layout"), markers_name(layout, "layout"), o);
  const ProgressCallback report(progress);
  py::list results;
  for (const std::string& path : paths) {
    DetectedMarkers found;
    {
      py::gil_scoped_release release;
      found = tracker.detect(path);
      report.message(fmt::format("{}: {} markers", path, found.named.named.size()));
    }
    results.append(detected_dict(found));
  }
  return sequence ? py::object(results) : py::object(results[0]);
}

/// The two cameras: a CAMS.json's path, or the paths of two camera files (left, right).
CameraPair cameras_of(const py::handle& value, std::string& name) {
  if (is_path(value)) {
    name = path_of(value).string();
    return read_camera_pair_file(path_of(value));
  }
  std::vector<fs::path> files;
  try {
    files = value.cast<std::vector<fs::path>>();
  } catch (const py::cast_error&) {
  }
  if (files.size() != 2)
    throw_bad_input(
        "cameras: expected a CAMS.json's path or the (left, right) camera files' paths");
  name = fmt::format("{} and {}", files[0].string(), files[1].string());
  CameraPair pair;
  pair.left = read_camera_file(files[0]);
  pair.right = read_camera_file(files[1]);
  return pair;
}

py::dict triangulate(const py::handle& left, const py::handle& right, const py::handle& cameras) {
  std::string cameras_name;
  const CameraPair pair = cameras_of(cameras, cameras_name);
  const std::string left_name = markers_name(left, "left"),
                    right_name = markers_name(right, "right");
  const Markers l = markers_value(left, "left");
  require_2d_markers(l, left_name);
  const Markers r = markers_value(right, "right");
  require_2d_markers(r, right_name);
  const StereoTriangulation result = triangulate_markers(l, r, pair.left, pair.right, cameras_name);
  require_triangulated(result, left_name, right_name);
  py::dict d;
  d["markers"] = markers_dict(result.points);
  d["names"] = result.points.names;
  d["positions"] = markers_array(result.points);
  d["report"] = python_value(triangulation_report(result));
  return d;
}

}  // namespace

void bind_capture(py::module_& m) {
  const MarkerDetectionOptions defaults;
  m.def("detect_markers", &detect, py::arg("photos"), py::kw_only(), py::arg("layout"),
        py::arg("color") = defaults.colour, py::arg("threshold") = defaults.blobs.threshold,
        py::arg("min_area") = defaults.blobs.min_area,
        py::arg("max_area") = defaults.blobs.max_area,
        py::arg("min_roundness") = defaults.blobs.min_roundness,
        py::arg("margin") = defaults.blobs.margin, py::arg("gate") = defaults.naming.gate,
        py::arg("max_rotation") = defaults.naming.max_rotation_deg, py::arg("colorspace") = "",
        py::arg("progress") = py::none(),
        R"(Coloured dot markers found in a photo and named after a layout, as crease markers
detect finds them; for a list of photos, tracked as with --frames: each photo's markers name
the next's.

photos: a photo's path (any format) or a list of them. layout: a markers CSV (name,x,y) of a
reference photo of the same view, or a dict of name to (x, y). color: the markers' R, G, B as
the photo stores it (0..1 for 8/16-bit files). threshold, min_area, max_area, min_roundness,
margin: the dots (score 0 grey .. 1 the colour, pixels); gate, max_rotation (degrees): the
naming; colorspace: the photo's when it declares none. progress: called with each photo's
count; it may raise to stop.

Returns, for one photo (a list of them for a list): a dict with "markers" (name to (x, y):
pixels, x right, y down, pixel centres at +0.5), "names" and "positions" (float64, (n, 2)) in
the layout's order, "not_found" (layout names without a dot), "extra" (dots naming no marker)
and "rms_px" (the layout's fit). The GIL is released.)");

  m.def("triangulate", &triangulate, py::arg("left"), py::arg("right"), py::kw_only(),
        py::arg("cameras"),
        R"(3D markers from two calibrated views, as crease triangulate places them: linear DLT,
then least-squares reprojection error.

left, right: the 2D markers each camera saw, a markers CSV (name,x,y; pixels) or a dict of
name to (x, y). cameras: CAMS.json ({"left": CAMERA, "right": CAMERA}) or the (left, right)
camera JSON files.

Returns a dict: "markers" (name to (x, y, z), world units), "names" and "positions" (float64,
(n, 3)) in the left set's order, and "report": what crease triangulate --report writes
("rms_px", "max_px", each marker's errors, "left_only", "right_only", "rejected").)");
}

}  // namespace crease::python
