// SPDX-License-Identifier: Apache-2.0
// crease.diff, crease.apply and crease.blend: the detail maps' operations on arrays, with the
// names, defaults and checks of `crease diff`, `crease apply` and `crease blend`.
#include <string>

#include <fmt/format.h>
#include <pybind11/stl/filesystem.h>

#include "io/examples_file.h"
#include "io/weights_file.h"
#include "method/expression_blend.h"
#include "method/expression_solve.h"
#include "nodes/detail/apply_detail.h"
#include "nodes/detail/normal_difference.h"
#include "nodes/error.h"
#include "python/bindings.h"
#include "python/image_arrays.h"
#include "python/python_values.h"

namespace crease::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

py::array diff(const py::handle& expression, const py::handle& neutral, const py::handle& mask,
               int highpass, const py::handle& out) {
  if (highpass < 0 || highpass > kMaxHighpassRadius)
    throw_bad_input(fmt::format("highpass: expected a radius of 0 to {} pixels, got {}",
                                kMaxHighpassRadius, highpass));
  const InputImage e = input_vector_image(expression, "expression");
  const InputImage n = input_vector_image(neutral, "neutral");
  require_same_size(e, "expression", n, "neutral");
  const Rect window = e.view.bounds();
  const InputImage k = input_mask(mask, "mask", window);
  OutputImage result(out, window, 4, {&e, &n, &k});
  {
    py::gil_scoped_release release;
    normal_difference(result.view(), e.view, n.view, k.view, window, {highpass});
  }
  return result.result();
}

py::array apply(const py::handle& base, const py::handle& detail, float strength,
                const std::string& mode, const py::handle& neutral, const py::handle& out) {
  if (mode != "add" && mode != "rnm")
    throw_bad_input(fmt::format("mode: expected \"add\" or \"rnm\", got \"{}\"", mode));
  if (!neutral.is_none() && mode != "rnm")
    throw_bad_input(
        "neutral is used by mode \"rnm\" only; mode \"add\" puts D on the base as it is");
  const InputImage b = input_vector_image(base, "base");
  const InputImage d = input_vector_image(detail, "diff");
  require_same_size(b, "base", d, "diff");
  InputImage n;
  if (!neutral.is_none()) {
    n = input_vector_image(neutral, "neutral");
    require_same_size(b, "base", n, "neutral");
  }
  const Rect window = b.view.bounds();
  OutputImage result(out, window, 4, {&b, &d, &n});
  ApplyDetailOptions options;
  options.strength = strength;
  options.mode = mode == "rnm" ? DetailMode::Rnm : DetailMode::Add;
  {
    py::gil_scoped_release release;
    apply_detail(result.view(), b.view, d.view, n.view, window, options);
  }
  return result.result();
}

/// The weights to blend with: a WEIGHTS.json's path or its contents as a dict, or solved from
/// markers exactly as `crease solve` solves them.
Weights blend_weights(const ExampleSet& set, const py::handle& weights, const py::handle& markers,
                      bool normalize, bool similarity, std::string& weights_name) {
  if (weights.is_none() == markers.is_none())
    throw_bad_input(
        "blend: give the weights (weights=W.json or a dict) or markers to solve them for "
        "(markers=M.csv or a dict)");
  if (!markers.is_none()) {
    if (normalize) throw_bad_input("blend: normalize applies to given weights, not to markers");
    const Markers frame = markers_value(markers, "markers");
    const std::string what = is_path(markers) ? path_of(markers).string() : "markers";
    return ExampleSolver(set, similarity).solve(frame, what).weights;
  }
  if (similarity) throw_bad_input("blend: similarity applies to markers, not to given weights");
  if (is_path(weights)) {
    weights_name = path_of(weights).string();
    return read_weights_file(path_of(weights), set.weight_names(), {normalize});
  }
  weights_name = "weights";
  return weights_from_json(json_value(weights, ""), weights_name, set.weight_names(), {normalize});
}

py::array blend(const fs::path& examples, const py::handle& weights, const py::handle& markers,
                bool normalize, bool similarity, const py::handle& out) {
  const ExampleSet set = read_examples_file(examples);
  std::string weights_name;
  const Weights w = blend_weights(set, weights, markers, normalize, similarity, weights_name);
  const BlendPlan plan = plan_blend(set, w, weights_name);
  OutputImage result(out, set.data_window, 4, {});
  {
    py::gil_scoped_release release;
    const BlendInputs read = read_blend_inputs(set, plan, examples.string());
    blend_examples(result.view(), plan, read.map_views, read.mask_views, set.data_window);
  }
  return result.result();
}

}  // namespace

void bind_detail(py::module_& m) {
  m.def("diff", &diff, py::arg("expression"), py::arg("neutral"), py::kw_only(),
        py::arg("mask") = py::none(), py::arg("highpass") = 0, py::arg("out") = py::none(),
        R"(The difference map D = N_expression − N_neutral, as crease diff computes it.

expression, neutral: normal maps (height, width, 3 or 4), xyz camera space and validity.
mask: where the detail applies, (height, width) or its first channel, soft 0..1.
highpass: 0, or the radius R of a validity-weighted Gaussian (σ = R/3) whose low-pass is
subtracted from D. out: a float32 (height, width, 4) array to write into.
Returns (height, width, 4): RGB = D, A = validity × mask (0 where an input is invalid or not
finite).)");

  m.def("apply", &apply, py::arg("base"), py::arg("diff"), py::kw_only(),
        py::arg("strength") = 1.0f, py::arg("mode") = "add", py::arg("neutral") = py::none(),
        py::arg("out") = py::none(),
        R"(Puts a difference map onto a base normal map, as crease apply does.

mode "add": normalize(base + strength·D); "rnm": the base rotated by strength times the arc
from the neutral (default: the base itself) to normalize(neutral + D). Returns (height,
width, 4): unit normals and validity.)");

  m.def("blend", &blend, py::arg("examples"), py::kw_only(), py::arg("weights") = py::none(),
        py::arg("markers") = py::none(), py::arg("normalize") = false,
        py::arg("similarity") = false, py::arg("out") = py::none(),
        R"(A difference map synthesized from an expression space, Σ c_i D_i (per region when the
weights have regions), as crease blend does.

examples: EXAMPLES.json. weights: a WEIGHTS.json path or the same as a dict
({"weights": {"neutral": 0.2, "smile": 0.8}}); or markers: a markers CSV or a dict of name to
(x, y, z), solved as crease solve does (similarity: rigid + uniform scale). normalize:
rescale given weights to sum to 1 instead of refusing them. Returns the examples' data
window, (height, width, 4).)");
}

}  // namespace crease::python
