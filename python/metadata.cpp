// SPDX-License-Identifier: Apache-2.0
#include "python/metadata.h"

#include <climits>
#include <cstdint>
#include <cstring>
#include <vector>

#include <Imath/half.h>
#include <fmt/format.h>

#include "nodes/error.h"

namespace crease::python {
namespace py = pybind11;

namespace {

OIIO::TypeDesc float_type(std::size_t n) {
  switch (n) {
    case 2:
      return OIIO::TypeVector2;
    case 3:
      return OIIO::TypeVector;
    case 9:
      return OIIO::TypeMatrix33;
    case 16:
      return OIIO::TypeMatrix44;
    default:
      return OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, int(n));
  }
}

int int_value(const py::handle& value, const std::string& where) {
  const long long v = value.cast<long long>();
  if (v < INT_MIN || v > INT_MAX)
    throw_bad_input(fmt::format("{}: {} is beyond a 32-bit integer's range", where, v));
  return int(v);
}

// bool is an int too
bool is_int(const py::handle& v) {
  return py::isinstance<py::int_>(v);
}
bool is_number(const py::handle& v) {
  return is_int(v) || py::isinstance<py::float_>(v);
}

template <class T>
T load(const unsigned char* at) {
  T v;
  std::memcpy(&v, at, sizeof(T));
  return v;
}

}  // namespace

py::dict metadata_dict(const OIIO::ParamValueList& metadata) {
  py::dict result;
  for (const OIIO::ParamValue& p : metadata) {
    const OIIO::TypeDesc type = p.type();
    const std::size_t n = std::size_t(p.nvalues()) * type.basevalues();
    py::list values;
    // Each base value from the raw data: ParamValue's indexed getters count whole elements, so
    // they would read a matrix's first value alone.
    const auto* data = static_cast<const unsigned char*>(p.data());
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned char* at = data + i * type.basesize();
      switch (OIIO::TypeDesc::BASETYPE(type.basetype)) {
        case OIIO::TypeDesc::STRING:
          values.append(py::str(reinterpret_cast<const OIIO::ustring*>(at)->string()));
          break;
        case OIIO::TypeDesc::FLOAT:
          values.append(py::float_(load<float>(at)));
          break;
        case OIIO::TypeDesc::DOUBLE:
          values.append(py::float_(load<double>(at)));
          break;
        case OIIO::TypeDesc::HALF:
          values.append(py::float_(float(load<half>(at))));
          break;
        case OIIO::TypeDesc::INT8:
          values.append(py::int_(load<std::int8_t>(at)));
          break;
        case OIIO::TypeDesc::UINT8:
          values.append(py::int_(load<std::uint8_t>(at)));
          break;
        case OIIO::TypeDesc::INT16:
          values.append(py::int_(load<std::int16_t>(at)));
          break;
        case OIIO::TypeDesc::UINT16:
          values.append(py::int_(load<std::uint16_t>(at)));
          break;
        case OIIO::TypeDesc::INT32:
          values.append(py::int_(load<std::int32_t>(at)));
          break;
        case OIIO::TypeDesc::UINT32:
          values.append(py::int_(load<std::uint32_t>(at)));
          break;
        case OIIO::TypeDesc::INT64:
          values.append(py::int_(load<std::int64_t>(at)));
          break;
        case OIIO::TypeDesc::UINT64:
          values.append(py::int_(load<std::uint64_t>(at)));
          break;
        default:
          values.append(py::none());
          break;  // pointers and unknown types: no value
      }
    }
    result[py::str(p.name().string())] = n == 1 ? py::object(values[0]) : py::object(values);
  }
  return result;
}

void set_metadata(OIIO::ParamValueList& metadata, const py::dict& values, const std::string& role) {
  for (const auto& [key_object, value] : values) {
    if (!py::isinstance<py::str>(key_object))
      throw_bad_input(fmt::format("{}: keys must be strings", role));
    const std::string key = py::str(key_object);
    const std::string where = fmt::format("{}[{}]", role, key);
    if (py::isinstance<py::str>(value)) {
      metadata.attribute(key, std::string(py::str(value)));
    } else if (is_int(value)) {
      metadata.attribute(key, int_value(value, where));
    } else if (py::isinstance<py::float_>(value)) {
      metadata.attribute(key, value.cast<float>());
    } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
      const py::sequence items = py::reinterpret_borrow<py::sequence>(value);
      if (items.size() == 0) throw_bad_input(fmt::format("{}: an empty list", where));
      bool strings = true, ints = true, numbers = true;
      for (const py::handle item : items) {
        strings = strings && py::isinstance<py::str>(item);
        ints = ints && is_int(item);
        numbers = numbers && is_number(item);
      }
      const int n = int(items.size());
      if (strings) {
        std::vector<OIIO::ustring> v;
        for (const py::handle item : items) v.emplace_back(std::string(py::str(item)));
        metadata.attribute(key, OIIO::TypeDesc(OIIO::TypeDesc::STRING, n), v.data());
      } else if (ints) {
        std::vector<int> v;
        for (const py::handle item : items) v.push_back(int_value(item, where));
        metadata.attribute(key, OIIO::TypeDesc(OIIO::TypeDesc::INT, n), v.data());
      } else if (numbers) {
        std::vector<float> v;
        for (const py::handle item : items) v.push_back(item.cast<float>());
        metadata.attribute(key, float_type(v.size()), v.data());
      } else {
        throw_bad_input(fmt::format("{}: a list must hold only strings or only numbers", where));
      }
    } else {
      throw_bad_input(
          fmt::format("{}: expected an int, a float, a str or a list of them, got {}", where,
                      std::string(py::str(py::type::handle_of(value).attr("__name__")))));
    }
  }
}

}  // namespace crease::python
