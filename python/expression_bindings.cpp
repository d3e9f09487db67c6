// SPDX-License-Identifier: Apache-2.0
// crease.ExpressionSpace: an EXAMPLES.json's weights for marker frames, as `crease solve` finds
// them (method/expression_solve.h), one frame at a time or over a sequence with the temporal
// term.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "io/examples_file.h"
#include "method/expression_solve.h"
#include "nodes/error.h"
#include "python/bindings.h"
#include "python/python_values.h"

namespace crease::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

py::dict weight_dict(const std::vector<std::string>& names, const WeightVector& v) {
  py::dict d;
  for (std::size_t i = 0; i < names.size(); ++i) d[py::str(names[i])] = v.values[i];
  return d;
}

/// One frame's weights, and what the next frame's temporal term starts from.
struct PyWeights {
  ExampleSolver::Solved solved;

  const Weights& w() const { return solved.weights; }
  /// WEIGHTS.json's contents (docs/formats/weights.md), as the CLI writes them.
  py::dict to_dict() const {
    py::dict d;
    d["weights"] = weight_dict(w().names, w().global);
    if (w().global.residual) d["residual"] = *w().global.residual;
    if (!w().regions.empty()) {
      py::list regions;
      for (const WeightVector& r : w().regions) {
        py::dict region;
        if (!r.mask.empty()) region["mask"] = r.mask;
        region["weights"] = weight_dict(w().names, r);
        if (r.residual) region["residual"] = *r.residual;
        regions.append(region);
      }
      d["regions"] = regions;
    }
    return d;
  }
};

/// A frame's markers: a path, a dict of name to coordinates, or an array (markers, 2 or 3) in
/// `names`' order.
Markers frame_markers(const py::handle& value, const std::vector<std::string>& names,
                      const std::string& role) {
  if (!py::isinstance<py::array>(value)) return markers_value(value, role);
  Eigen::MatrixXd positions;
  try {
    positions = value.cast<Eigen::MatrixXd>();
  } catch (const py::cast_error&) {
    throw_bad_input(fmt::format("{}: expected a numeric array (markers, 3)", role));
  }
  if (positions.rows() != Eigen::Index(names.size()) ||
      (positions.cols() != 2 && positions.cols() != 3))
    throw_bad_input(
        fmt::format("{}: expected an array of shape ({}, 3), one row per marker in "
                    "marker_names' order; got ({}, {})",
                    role, names.size(), positions.rows(), positions.cols()));
  if (!positions.allFinite())
    throw_bad_input(fmt::format("{}: a coordinate is not a finite number", role));
  return {names, std::move(positions)};
}

class PyExpressionSpace {
 public:
  PyExpressionSpace(const fs::path& examples, bool similarity)
      : set_(read_examples_file(examples)), solver_(set_, similarity) {}

  std::vector<std::string> weight_names() const { return set_.weight_names(); }
  const std::vector<std::string>& marker_names() const { return set_.neutral.names; }

  PyWeights solve(const py::handle& markers, double lambda, const PyWeights* previous) const {
    check_lambda(lambda);
    if (lambda != 0 && previous == nullptr)
      throw_bad_input("solve: lambda keeps the weights near the previous frame's; give previous=");
    const Markers frame = frame_markers(markers, marker_names(), "markers");
    // An array first: asking one for __fspath__ costs a failed attribute lookup on every frame.
    const std::string what = !py::isinstance<py::array>(markers) && is_path(markers)
                                 ? path_of(markers).string()
                                 : "markers";
    py::gil_scoped_release release;
    return {solver_.solve(frame, what, lambda, previous ? &previous->solved : nullptr)};
  }

  /// As `crease solve --frames ... --lambda λ`: each frame's solve starts its temporal term from
  /// the one before.
  std::vector<PyWeights> solve_sequence(const py::sequence& frames, double lambda) const {
    check_lambda(lambda);
    std::vector<Markers> markers;
    std::vector<std::string> what;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const std::string role = fmt::format("frames[{}]", i);
      markers.push_back(frame_markers(frames[i], marker_names(), role));
      what.push_back(is_path(frames[i]) ? path_of(frames[i]).string() : role);
    }
    py::gil_scoped_release release;
    std::vector<PyWeights> result;
    for (std::size_t i = 0; i < markers.size(); ++i)
      result.push_back({solver_.solve(markers[i], what[i], lambda,
                                      result.empty() ? nullptr : &result.back().solved)});
    return result;
  }

 private:
  static void check_lambda(double lambda) {
    if (!(lambda >= 0) || !std::isfinite(lambda))
      throw_bad_input(fmt::format("lambda: expected a finite number ≥ 0, got {}", lambda));
  }

  ExampleSet set_;
  ExampleSolver solver_;  // refers to set_
};

}  // namespace

void bind_expression(py::module_& m) {
  py::class_<PyWeights>(m, "Weights",
                        "One frame's expression-space weights (c_i ≥ 0, Σ c_i = 1), as "
                        "WEIGHTS.json holds them.")
      .def_property_readonly(
          "names", [](const PyWeights& w) { return w.w().names; },
          "\"neutral\", then the examples: the order of values")
      .def_property_readonly(
          "values",
          [](const PyWeights& w) { return Eigen::VectorXd(w.solved.whole.regions[0].weights); },
          "the whole-face weights as an array, in names' order")
      .def_property_readonly(
          "weights", [](const PyWeights& w) { return weight_dict(w.w().names, w.w().global); },
          "the whole-face weights, name to weight")
      .def_property_readonly(
          "residual", [](const PyWeights& w) { return w.w().global.residual.value_or(0.0); },
          "|G − Σ c_i G_i| at these weights, marker units")
      .def_property_readonly(
          "sum_multiplier",
          [](const PyWeights& w) { return w.solved.whole.regions[0].sum_multiplier; },
          "μ of the KKT conditions Aᵀ(A c − G) + λ(c − c_prev) + μ·1 − ν = 0")
      .def_property_readonly(
          "bound_multipliers",
          [](const PyWeights& w) {
            return Eigen::VectorXd(w.solved.whole.regions[0].bound_multipliers);
          },
          "ν of the KKT conditions: ν ≥ 0, zero where c > 0")
      .def_property_readonly(
          "rigid_rms", [](const PyWeights& w) { return w.solved.whole.rigid_rms; },
          "the stabilization's RMS residual on the rigid markers (0 without them)")
      .def("to_dict", &PyWeights::to_dict,
           "WEIGHTS.json's contents as crease solve writes them (with \"regions\" when the "
           "space has regions)")
      .def("__repr__", [](const PyWeights& w) {
        std::string text = "<crease.Weights";
        for (std::size_t i = 0; i < w.w().names.size(); ++i)
          text += fmt::format(" {}={:.4g}", w.w().names[i], w.w().global.values[i]);
        return text + ">";
      });

  py::class_<PyExpressionSpace>(m, "ExpressionSpace",
                                "An EXAMPLES.json's expression space: weights c for new markers G "
                                "minimising |G − Σ c_i G_i|² with Σ c_i = 1, c_i ≥ 0, after "
                                "stabilization on the rigid markers.")
      .def(py::init<const fs::path&, bool>(), py::arg("examples"), py::kw_only(),
           py::arg("similarity") = false,
           "Reads EXAMPLES.json (its markers; the maps only as far as their headers). "
           "similarity: stabilize with rigid motion + uniform scale instead of rigid motion.")
      .def_property_readonly("weight_names", &PyExpressionSpace::weight_names)
      .def_property_readonly("marker_names", &PyExpressionSpace::marker_names,
                             "the neutral's markers: the row order of an array of markers")
      .def("solve", &PyExpressionSpace::solve, py::arg("markers"), py::kw_only(),
           py::arg("lambda_") = 0.0, py::arg("previous") = py::none(),
           "The weights for one frame's markers: a markers CSV's path, a dict of name to (x, y, "
           "z), or an array (markers, 3) in marker_names' order. With previous (the last frame's "
           "Weights) and lambda_ > 0 the temporal term λ|c − c_prev|² keeps them near it.")
      .def("solve_sequence", &PyExpressionSpace::solve_sequence, py::arg("frames"), py::kw_only(),
           py::arg("lambda_") = 0.0,
           "The weights of every frame in order, as crease solve --frames --lambda finds them: "
           "each frame's temporal term starts from the frame before.");
}

}  // namespace crease::python
