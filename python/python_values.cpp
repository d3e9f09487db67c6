// SPDX-License-Identifier: Apache-2.0
#include "python/python_values.h"

#include <cmath>
#include <vector>

#include <Python.h>
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "io/marker_file.h"
#include "nodes/error.h"

namespace crease::python {
namespace py = pybind11;

namespace {

std::string type_name(const py::handle& value) {
  return py::str(py::type::handle_of(value).attr("__name__"));
}

}  // namespace

bool is_path(const py::handle& value) {
  return py::isinstance<py::str>(value) || PyObject_HasAttrString(value.ptr(), "__fspath__");
}

std::filesystem::path path_of(const py::handle& value) {
  return std::filesystem::path(
      std::string(py::str(py::module_::import("os").attr("fspath")(value))));
}

nlohmann::json json_value(const py::handle& value, const std::string& where) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::array>(value)) return json_value(value.attr("tolist")(), where);
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value) || PyIndex_Check(value.ptr())) {
    try {
      return value.cast<long long>();
    } catch (const py::cast_error&) {
      throw_bad_input(fmt::format("{}: {} is beyond a 64-bit integer's range", where,
                                  std::string(py::str(value))));
    }
  }
  if (py::isinstance<py::str>(value) || PyObject_HasAttrString(value.ptr(), "__fspath__"))
    return path_of(value).string();
  if (py::isinstance<py::float_>(value) || PyObject_HasAttrString(value.ptr(), "__float__"))
    return value.cast<double>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& [key, item] : py::reinterpret_borrow<py::dict>(value)) {
      if (!py::isinstance<py::str>(key))
        throw_bad_input(fmt::format("{}: keys must be strings, got {}", where, type_name(key)));
      const std::string name = py::str(key);
      object[name] = json_value(item, where.empty() ? name : where + "." + name);
    }
    return object;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::json array = nlohmann::json::array();
    std::size_t i = 0;
    for (const py::handle item : py::reinterpret_borrow<py::sequence>(value))
      array.push_back(json_value(item, fmt::format("{}[{}]", where, i++)));
    return array;
  }
  throw_bad_input(
      fmt::format("{}: a {} has no JSON form (expected a dict, list, str, number, bool "
                  "or None)",
                  where.empty() ? "the document" : where, type_name(value)));
}

Markers markers_value(const py::handle& value, const std::string& role) {
  if (is_path(value)) return read_marker_file(path_of(value));
  if (!py::isinstance<py::dict>(value))
    throw_bad_input(
        fmt::format("{}: expected a markers CSV's path or a dict of name to (x, y, z), "
                    "got {}",
                    role, type_name(value)));
  const py::dict markers = py::reinterpret_borrow<py::dict>(value);
  if (markers.empty()) throw_bad_input(fmt::format("{}: no markers", role));
  if (markers.size() > std::size_t(kMaxMarkers))
    throw_bad_input(fmt::format("{}: {} markers, more than the {} a markers file may hold", role,
                                markers.size(), kMaxMarkers));
  Markers result;
  int dimensions = 0;
  std::vector<double> values;
  for (const auto& [key, point] : markers) {
    if (!py::isinstance<py::str>(key))
      throw_bad_input(
          fmt::format("{}: marker names must be strings, got {}", role, type_name(key)));
    const std::string name = py::str(key);
    if (name.empty()) throw_bad_input(fmt::format("{}: an empty marker name", role));
    std::vector<double> xyz;
    try {
      xyz = point.cast<std::vector<double>>();
    } catch (const py::cast_error&) {
      throw_bad_input(fmt::format("{}[{}]: expected (x, y) or (x, y, z), got {}", role, name,
                                  type_name(point)));
    }
    if (xyz.size() != 2 && xyz.size() != 3)
      throw_bad_input(
          fmt::format("{}[{}]: expected 2 or 3 coordinates, got {}", role, name, xyz.size()));
    if (dimensions == 0) dimensions = int(xyz.size());
    if (int(xyz.size()) != dimensions)
      throw_bad_input(fmt::format("{}[{}]: {} coordinates where the first marker has {}", role,
                                  name, xyz.size(), dimensions));
    for (double v : xyz)
      if (!std::isfinite(v))
        throw_bad_input(fmt::format("{}[{}]: a coordinate is not a finite number", role, name));
    result.names.push_back(name);
    values.insert(values.end(), xyz.begin(), xyz.end());
  }
  result.positions.resize(Eigen::Index(result.names.size()), dimensions);
  for (Eigen::Index r = 0; r < result.positions.rows(); ++r)
    for (int c = 0; c < dimensions; ++c)
      result.positions(r, c) = values[std::size_t(r) * dimensions + c];
  return result;
}

py::object python_value(const nlohmann::ordered_json& value) {
  switch (value.type()) {
    case nlohmann::ordered_json::value_t::object: {
      py::dict d;
      for (const auto& [key, item] : value.items()) d[py::str(key)] = python_value(item);
      return d;
    }
    case nlohmann::ordered_json::value_t::array: {
      py::list l;
      for (const auto& item : value) l.append(python_value(item));
      return l;
    }
    case nlohmann::ordered_json::value_t::string:
      return py::str(value.get<std::string>());
    case nlohmann::ordered_json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer:
      return py::int_(value.get<long long>());
    case nlohmann::ordered_json::value_t::number_unsigned:
      return py::int_(value.get<unsigned long long>());
    case nlohmann::ordered_json::value_t::number_float:
      return py::float_(value.get<double>());
    default:
      return py::none();
  }
}

py::dict markers_dict(const Markers& markers) {
  py::dict d;
  for (Eigen::Index r = 0; r < markers.positions.rows(); ++r) {
    py::tuple point(markers.positions.cols());
    for (Eigen::Index c = 0; c < markers.positions.cols(); ++c)
      point[std::size_t(c)] = py::float_(markers.positions(r, c));
    d[py::str(markers.names[std::size_t(r)])] = point;
  }
  return d;
}

py::array_t<double> markers_array(const Markers& markers) {
  py::array_t<double> a(
      {py::ssize_t(markers.positions.rows()), py::ssize_t(markers.positions.cols())});
  auto view = a.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < markers.positions.rows(); ++r)
    for (Eigen::Index c = 0; c < markers.positions.cols(); ++c)
      view(r, c) = markers.positions(r, c);
  return a;
}

}  // namespace crease::python
