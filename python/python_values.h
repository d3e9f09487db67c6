// SPDX-License-Identifier: Apache-2.0
#pragma once

// Python values as the structures Crease's file formats describe, so that a dict passed to a
// binding is validated exactly as the file it stands for (WEIGHTS.json, SCENE.json, a markers
// CSV) would be.

#include <filesystem>
#include <string>
#include <type_traits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "nodes/capture/markers.h"
#include "nodes/error.h"

namespace crease::python {

/// A dict, list, str, int, float, bool or None (and numpy scalars, os.PathLike as a str) as
/// JSON. Throws BadInput naming `where` for a non-str key or a value of another type.
nlohmann::json json_value(const pybind11::handle& value, const std::string& where);

/// Whether `value` names a file: a str or an os.PathLike.
bool is_path(const pybind11::handle& value);
std::filesystem::path path_of(const pybind11::handle& value);

/// Markers from a markers CSV's path (read_marker_file) or a dict of name to (x, y) or
/// (x, y, z), every entry of one dimension. Throws BadInput naming `role` for anything else, a
/// non-finite coordinate, an empty dict or one of more than kMaxMarkers markers.
Markers markers_value(const pybind11::handle& value, const std::string& role);

/// A JSON document as Python values: objects as dicts (in the document's order), arrays as
/// lists, numbers as int or float (the same doubles), strings, bools and None.
pybind11::object python_value(const nlohmann::ordered_json& value);

/// `markers` as a dict of name to (x, y) or (x, y, z), in their order.
pybind11::dict markers_dict(const Markers& markers);

/// `markers`' positions as a float64 array (markers, 2 or 3), in their order.
pybind11::array_t<double> markers_array(const Markers& markers);

/// A keyword argument's range check: BadInput "WHAT: expected LO to HI, got VALUE" unless
/// lo ≤ value ≤ hi (NaN is outside every range); the bounds take the value's type.
template <class T>
void require_in(T value, std::type_identity_t<T> lo, std::type_identity_t<T> hi, const char* what) {
  if (!(value >= lo && value <= hi))
    throw_bad_input(fmt::format("{}: expected {} to {}, got {}", what, lo, hi, value));
}

}  // namespace crease::python
