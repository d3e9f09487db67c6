// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/params.h"

#include "plugin/support/host.h"
#include "plugin/support/status.h"

namespace crease::ofx {
namespace {

const OfxParameterSuiteV1& param_suite() {
  return *suites().param;
}

}  // namespace

ParamDefiner::ParamDefiner(OfxParamSetHandle set) : set_(set) {
  if (!set) throw HostError(kOfxStatErrBadHandle, "the host gave a null parameter set");
}

PropertySet ParamDefiner::define(const char* type, const char* name, const char* label,
                                 const char* hint) {
  OfxPropertySetHandle props = nullptr;
  check(param_suite().paramDefine(set_, type, name, &props), "paramDefine", name);
  PropertySet p(props);
  p.set_string(kOfxPropLabel, label);
  p.set_string(kOfxParamPropHint, hint);
  p.set_string(kOfxParamPropScriptName, name);
  return p;
}

PropertySet ParamDefiner::add_double(const char* name, const char* label, const char* hint,
                                     double value, const DoubleRange& range,
                                     const char* double_type) {
  PropertySet p = define(kOfxParamTypeDouble, name, label, hint);
  p.set_string(kOfxParamPropDoubleType, double_type);
  p.set_double(kOfxParamPropDefault, value);
  p.set_double(kOfxParamPropMin, range.min);
  p.set_double(kOfxParamPropMax, range.max);
  p.set_double(kOfxParamPropDisplayMin, range.display_min);
  p.set_double(kOfxParamPropDisplayMax, range.display_max);
  return p;
}

PropertySet ParamDefiner::add_int(const char* name, const char* label, const char* hint, int value,
                                  int min, int max, int display_max) {
  PropertySet p = define(kOfxParamTypeInteger, name, label, hint);
  p.set_int(kOfxParamPropDefault, value);
  p.set_int(kOfxParamPropMin, min);
  p.set_int(kOfxParamPropMax, max);
  p.set_int(kOfxParamPropDisplayMin, min);
  p.set_int(kOfxParamPropDisplayMax, display_max);
  return p;
}

PropertySet ParamDefiner::add_bool(const char* name, const char* label, const char* hint,
                                   bool value) {
  PropertySet p = define(kOfxParamTypeBoolean, name, label, hint);
  p.set_int(kOfxParamPropDefault, value ? 1 : 0);
  return p;
}

PropertySet ParamDefiner::add_choice(const char* name, const char* label, const char* hint,
                                     std::initializer_list<const char*> options, int value) {
  PropertySet p = define(kOfxParamTypeChoice, name, label, hint);
  p.set_strings(kOfxParamPropChoiceOption, options);
  p.set_int(kOfxParamPropDefault, value);
  return p;
}

PropertySet ParamDefiner::add_string(const char* name, const char* label, const char* hint,
                                     bool file_path) {
  PropertySet p = define(kOfxParamTypeString, name, label, hint);
  p.set_string(kOfxParamPropStringMode,
               file_path ? kOfxParamStringIsFilePath : kOfxParamStringIsSingleLine);
  if (file_path) p.set_int(kOfxParamPropStringFilePathExists, 1);
  p.set_string(kOfxParamPropDefault, "");
  return p;
}

PropertySet ParamDefiner::add_double2d(const char* name, const char* label, const char* hint,
                                       std::array<double, 2> value, const char* double_type) {
  PropertySet p = define(kOfxParamTypeDouble2D, name, label, hint);
  p.set_string(kOfxParamPropDoubleType, double_type);
  p.set_string(kOfxParamPropDefaultCoordinateSystem, kOfxParamCoordinatesCanonical);
  p.set_doubles(kOfxParamPropDefault, {value[0], value[1]});
  return p;
}

PropertySet ParamDefiner::add_double3d(const char* name, const char* label, const char* hint,
                                       std::array<double, 3> value, const DoubleRange& range) {
  PropertySet p = define(kOfxParamTypeDouble3D, name, label, hint);
  p.set_doubles(kOfxParamPropDefault, {value[0], value[1], value[2]});
  p.set_doubles(kOfxParamPropMin, {range.min, range.min, range.min});
  p.set_doubles(kOfxParamPropMax, {range.max, range.max, range.max});
  p.set_doubles(kOfxParamPropDisplayMin, {range.display_min, range.display_min, range.display_min});
  p.set_doubles(kOfxParamPropDisplayMax, {range.display_max, range.display_max, range.display_max});
  p.set_strings(kOfxParamPropDimensionLabel, {"x", "y", "z"});
  return p;
}

PropertySet ParamDefiner::add_rgb(const char* name, const char* label, const char* hint,
                                  std::array<double, 3> value) {
  PropertySet p = define(kOfxParamTypeRGB, name, label, hint);
  p.set_doubles(kOfxParamPropDefault, {value[0], value[1], value[2]});
  return p;
}

ParamValues::ParamValues(OfxParamSetHandle set, OfxTime time) : set_(set), time_(time) {
  if (!set) throw HostError(kOfxStatErrBadHandle, "the host gave a null parameter set");
}

OfxParamHandle ParamValues::handle(const char* name) const {
  OfxParamHandle h = nullptr;
  check(param_suite().paramGetHandle(set_, name, &h, nullptr), "paramGetHandle", name);
  if (!h) throw HostError(kOfxStatErrBadHandle, std::string("parameter ") + name + ": null handle");
  return h;
}

double ParamValues::get_double(const char* name) const {
  double v = 0;
  check(param_suite().paramGetValueAtTime(handle(name), time_, &v), "paramGetValueAtTime", name);
  return v;
}

int ParamValues::get_int(const char* name) const {
  int v = 0;
  check(param_suite().paramGetValueAtTime(handle(name), time_, &v), "paramGetValueAtTime", name);
  return v;
}

bool ParamValues::get_bool(const char* name) const {
  return get_int(name) != 0;
}
int ParamValues::get_choice(const char* name) const {
  return get_int(name);
}

std::string ParamValues::get_string(const char* name) const {
  char* v = nullptr;
  check(param_suite().paramGetValueAtTime(handle(name), time_, &v), "paramGetValueAtTime", name);
  return v ? std::string(v) : std::string();
}

std::array<double, 2> ParamValues::get_double2d(const char* name) const {
  std::array<double, 2> v{};
  check(param_suite().paramGetValueAtTime(handle(name), time_, &v[0], &v[1]), "paramGetValueAtTime",
        name);
  return v;
}

std::array<double, 3> ParamValues::get_double3d(const char* name) const {
  std::array<double, 3> v{};
  check(param_suite().paramGetValueAtTime(handle(name), time_, &v[0], &v[1], &v[2]),
        "paramGetValueAtTime", name);
  return v;
}

}  // namespace crease::ofx
