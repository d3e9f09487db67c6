// SPDX-License-Identifier: Apache-2.0
// crease.fit and crease.bake: the generic face fitted to 3D markers, as `crease fit` fits it
// (method/landmark_matching.h, nodes/mesh/face_fit.h), and vector maps moved between a camera's
// image and a mesh's UV layout, as `crease bake` moves them (method/map_baking.h).
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "io/atomic_output.h"
#include "io/camera_file.h"
#include "io/landmarks_file.h"
#include "io/mesh_file.h"
#include "method/landmark_matching.h"
#include "method/map_baking.h"
#include "nodes/error.h"
#include "nodes/mesh/uv_padding.h"
#include "python/bindings.h"
#include "python/image_arrays.h"
#include "python/progress_callback.h"
#include "python/python_values.h"

namespace crease::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

template <class T>
py::array_t<T> rows_array(const std::vector<T>& values, py::ssize_t columns) {
  py::array_t<T> a({py::ssize_t(values.size()) / columns, columns});
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

template <class Vector>
py::array_t<double> points_array(const std::vector<Vector>& points) {
  std::vector<double> flat;
  flat.reserve(points.size() * Vector::RowsAtCompileTime);
  for (const Vector& p : points) flat.insert(flat.end(), p.data(), p.data() + p.size());
  return rows_array(flat, Vector::RowsAtCompileTime);
}

py::array_t<int> index_array(const std::vector<int>& indices) {
  py::array_t<int> a(py::ssize_t(indices.size()));
  std::copy(indices.begin(), indices.end(), a.mutable_data());
  return a;
}

/// A mesh as arrays, in USD's terms: points, per-face corner counts, per-corner point indices,
/// and the UVs with their per-corner indices (None without UVs).
py::dict mesh_dict(const Mesh& mesh) {
  py::dict d;
  d["vertices"] = points_array(mesh.positions);
  d["face_vertex_counts"] = index_array(mesh.face_sizes);
  d["face_vertex_indices"] = index_array(mesh.position_indices);
  d["uvs"] = mesh.has_uvs() ? py::object(points_array(mesh.uvs)) : py::object(py::none());
  d["uv_indices"] =
      mesh.has_uvs() ? py::object(index_array(mesh.uv_indices)) : py::object(py::none());
  return d;
}

py::dict fit(const fs::path& generic_path, const fs::path& landmarks_path,
             const py::handle& markers_value_, double lambda, const std::optional<fs::path>& output,
             const py::object& progress) {
  if (!(lambda >= 0) || !std::isfinite(lambda))
    throw_bad_input(fmt::format("lambda_: expected a finite number ≥ 0, got {}", lambda));
  const std::string generic = generic_path.string(), landmarks_name = landmarks_path.string();
  const std::string markers_name =
      is_path(markers_value_) ? path_of(markers_value_).string() : "markers";
  const Markers markers = markers_value(markers_value_, "markers");
  std::vector<fs::path> inputs{generic_path, landmarks_path};
  if (is_path(markers_value_)) inputs.push_back(path_of(markers_value_));
  std::optional<AtomicOutput> out;
  if (output) out.emplace(*output, inputs);
  const ProgressCallback report(progress);
  FaceFit result;
  MatchedLandmarks matching;
  {
    py::gil_scoped_release release;
    const Mesh mesh = read_mesh_file(generic);
    const std::vector<Landmark> landmarks =
        read_landmarks_file(landmarks_name, mesh.vertex_count(), generic);
    matching = match_landmarks(landmarks, markers, markers_name, landmarks_name);
    report.message(fmt::format("matched {} of {} landmarks to {}", matching.matched.size(),
                               landmarks.size(), markers_name));
    FaceFitOptions options;
    options.lambda = lambda;
    result = fit_face(mesh, matching.matched, options, generic);
    report.message(fmt::format("fit, lambda {:g}", lambda));
    if (out) {
      write_mesh_file(*out, result.mesh);
      report.message(fmt::format("wrote {}", output->string()));
    }
  }
  py::dict d = mesh_dict(result.mesh);
  py::dict r;
  r["landmarks"] = matching.matched.size();
  r["max_landmark_error"] = result.max_landmark_error;
  r["prealignment_rms"] = result.prealignment_rms;
  r["scale"] = result.prealignment.scale;
  r["flipped_triangles"] = result.flipped_triangles;
  r["triangles"] = result.triangles;
  r["unmatched"] = matching.unmatched;
  d["report"] = r;
  return d;
}

py::array bake(const fs::path& mesh_path, const py::handle& map, const fs::path& camera_path,
               std::optional<int> size, int padding, bool inverse, double min_facing,
               double depth_tolerance, const py::object& progress) {
  if (!inverse && !size)
    throw_bad_input("bake: give the UV layout's size with size=N (N x N texels)");
  if (inverse && size)
    throw_bad_input("bake: size is the layout to bake into; inverse takes the UV map's own");
  if (size) require_in<double>(*size, 1, 1 << 20, "size");
  require_in<double>(padding, 0, kMaxUvPadding, "padding");
  require_in<double>(min_facing, -1, 1, "min_facing");
  if (!(depth_tolerance >= 0) || !std::isfinite(depth_tolerance))
    throw_bad_input(
        fmt::format("depth_tolerance: expected a finite number ≥ 0, got {}", depth_tolerance));
  const InputImage m = input_vector_image(map, "map");
  const std::string mesh_name = mesh_path.string();
  const ProgressCallback report(progress);
  Image result;
  {
    py::gil_scoped_release release;
    const Mesh mesh = read_mesh_file(mesh_path);
    require_uv_layout(mesh, mesh_name);
    const Camera camera = read_camera_file(camera_path);
    const Rect bounds = m.view.bounds();
    if (!inverse && bounds != Rect::from_size(camera.width, camera.height))
      throw_bad_input(fmt::format(
          "map: the array is {}x{} but {} describes a {}x{} image; the map must be the "
          "camera's image",
          bounds.width(), bounds.height(), camera_path.string(), camera.width, camera.height));
    if (inverse && bounds.width() != bounds.height())
      throw_bad_input(fmt::format("map: a UV map is square; this array is {}x{}", bounds.width(),
                                  bounds.height()));
    MapBake settings;
    settings.step = [&](const std::string& what) { report.message(what); };
    settings.options.min_facing = min_facing;
    settings.options.depth_tolerance = depth_tolerance;
    result = inverse ? bake_uv_map(m.view, mesh, camera, mesh_name, settings)
                     : bake_camera_map(m.view, mesh, camera, mesh_name, *size, padding, settings);
  }
  return image_array(std::move(result));
}

}  // namespace

void bind_mesh(py::module_& m) {
  m.def("fit", &fit, py::arg("generic"), py::arg("landmarks"), py::arg("markers"), py::kw_only(),
        py::arg("lambda_") = FaceFitOptions{}.lambda, py::arg("output") = std::nullopt,
        py::arg("progress") = py::none(),
        R"(The generic face deformed so its landmark vertices land on 3D markers, as crease fit
deforms it (a similarity, then a 3D thin-plate spline); UVs and faces are kept.

generic: the generic face (OBJ). landmarks: LANDMARKS.json ({"marker_name": vertex_index},
from 0 in v-line order). markers: a 3D markers CSV (name,x,y,z) or a dict of name to
(x, y, z), matched by name. lambda_: regularisation in world units (0 puts every landmark on
its marker). output: an OBJ to write as crease fit writes it. progress: called with each
stage's description.

Returns a dict: "vertices" (float64, (n, 3), world units), "face_vertex_counts" and
"face_vertex_indices" (int32: corners per face, 0-based vertex per corner, as USD's mesh has
them), "uvs" ((m, 2), v up) and "uv_indices" (per corner), and "report": "landmarks" used,
"max_landmark_error", "prealignment_rms", "scale", "flipped_triangles" of "triangles", and
"unmatched" (landmarks without a marker). The GIL is released.)");

  const BakeOptions defaults;
  m.def("bake", &bake, py::arg("mesh"), py::arg("map"), py::kw_only(), py::arg("camera"),
        py::arg("size") = std::nullopt, py::arg("padding") = UvPaddingOptions{}.texels,
        py::arg("inverse") = false, py::arg("min_facing") = defaults.min_facing,
        py::arg("depth_tolerance") = defaults.depth_tolerance, py::arg("progress") = py::none(),
        R"(A camera-space vector map moved into a mesh's UV layout and tangent space, as crease
bake moves it; with inverse, a UV map moved back into the camera's image.

mesh: an OBJ with UVs, in the camera's world units. map: (height, width, 3 or 4) float32,
RGB the vector (camera space: x right, y up, z toward the camera), A validity, the camera's
image size; with inverse, a square UV map in tangent space (x = +u, y = +v, z = the normal).
camera: the camera JSON. size: the layout's N x N texels (needed unless inverse). padding:
texels around what was seen (RGB extrapolated, A = 0). min_facing: seen only where N.V
exceeds it. depth_tolerance: the occlusion test's, relative to the depth. progress: called
with each stage's description.

Returns (size, size, 4) or, with inverse, (camera height, camera width, 4). The GIL is
released.)");
}

}  // namespace crease::python
