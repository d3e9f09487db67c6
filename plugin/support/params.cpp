// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/params.h"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "nodes/error.h"
#include "plugin/support/host.h"
#include "plugin/support/status.h"

namespace crease::ofx {
namespace {

const OfxParameterSuiteV1& param_suite() {
  return *suites().param;
}

// Hosts need not hold a value within the declared bounds (a script, an old project, a host that
// ignores OfxParamPropMin/Max can set anything), and a value outside them is what the effect was
// never written for (a Gaussian of radius 3·10⁴ px, a menu index past the list): bad input,
// named, rather than clamped to something the user did not ask for.
double within(double v, double min, double max, const std::string& label) {
  if (!(v >= min && v <= max))
    throw_bad_input(
        fmt::format("{}: {} is outside its range {:.15g} to {:.15g}", label, v, min, max));
  return v;
}

void finite(std::span<const double> v, const std::string& label) {
  for (double x : v)
    if (!std::isfinite(x)) throw_bad_input(fmt::format("{}: {} is not a finite number", label, x));
}

}  // namespace

const PageParam kControlsPage{"controls_page", "Controls"};

ParamDefiner::ParamDefiner(OfxParamSetHandle set) : set_(set) {
  if (!set) throw HostError(kOfxStatErrBadHandle, "the host gave a null parameter set");
}

ParamDefiner::ParamDefiner(OfxParamSetHandle set, Page page, std::string parent)
    : set_(set), page_(std::move(page)), parent_(std::move(parent)) {}

ParamDefiner ParamDefiner::page(const PageParam& p) const {
  OfxPropertySetHandle props = nullptr;
  check(param_suite().paramDefine(set_, kOfxParamTypePage, p.name.c_str(), &props), "paramDefine",
        p.name);
  PropertySet page(props);
  page.set_string(kOfxPropLabel, p.label);
  return ParamDefiner(set_, {page, std::make_shared<int>(0)}, {});
}

ParamDefiner ParamDefiner::group(const GroupParam& g) const {
  define(kOfxParamTypeGroup, g.name, g.label, g.hint);
  return ParamDefiner(set_, page_, g.name);
}

PropertySet ParamDefiner::define(const char* type, const std::string& name,
                                 const std::string& label, const std::string& hint) const {
  OfxPropertySetHandle props = nullptr;
  check(param_suite().paramDefine(set_, type, name.c_str(), &props), "paramDefine", name);
  PropertySet p(props);
  p.set_string(kOfxPropLabel, label);
  p.set_string(kOfxParamPropHint, hint);
  p.set_string(kOfxParamPropScriptName, name);
  if (!parent_.empty()) p.set_string(kOfxParamPropParent, parent_);
  if (page_.props) page_.props.set_string(kOfxParamPropPageChild, name, (*page_.children)++);
  return p;
}

PropertySet ParamDefiner::add(const DoubleParam& d) const {
  PropertySet p = define(kOfxParamTypeDouble, d.name, d.label, d.hint);
  p.set_string(kOfxParamPropDoubleType, kOfxParamDoubleTypePlain);
  p.set_double(kOfxParamPropDefault, d.value);
  p.set_double(kOfxParamPropMin, d.range.min);
  p.set_double(kOfxParamPropMax, d.range.max);
  p.set_double(kOfxParamPropDisplayMin, d.range.display_min);
  p.set_double(kOfxParamPropDisplayMax, d.range.display_max);
  return p;
}

PropertySet ParamDefiner::add(const IntParam& d) const {
  PropertySet p = define(kOfxParamTypeInteger, d.name, d.label, d.hint);
  p.set_int(kOfxParamPropDefault, d.value);
  p.set_int(kOfxParamPropMin, d.min);
  p.set_int(kOfxParamPropMax, d.max);
  p.set_int(kOfxParamPropDisplayMin, d.min);
  p.set_int(kOfxParamPropDisplayMax, d.display_max);
  return p;
}

PropertySet ParamDefiner::add(const BoolParam& d) const {
  PropertySet p = define(kOfxParamTypeBoolean, d.name, d.label, d.hint);
  p.set_int(kOfxParamPropDefault, d.value ? 1 : 0);
  return p;
}

PropertySet ParamDefiner::add(const ChoiceParam& d) const {
  PropertySet p = define(kOfxParamTypeChoice, d.name, d.label, d.hint);
  p.set_strings(kOfxParamPropChoiceOption, d.options);
  p.set_int(kOfxParamPropDefault, d.value);
  return p;
}

PropertySet ParamDefiner::add(const StringParam& d) const {
  PropertySet p = define(kOfxParamTypeString, d.name, d.label, d.hint);
  p.set_string(kOfxParamPropStringMode,
               d.file_path ? kOfxParamStringIsFilePath : kOfxParamStringIsSingleLine);
  if (d.file_path) p.set_int(kOfxParamPropStringFilePathExists, 1);
  p.set_string(kOfxParamPropDefault, "");
  return p;
}

PropertySet ParamDefiner::add(const Double2DParam& d) const {
  PropertySet p = define(kOfxParamTypeDouble2D, d.name, d.label, d.hint);
  p.set_string(kOfxParamPropDoubleType, d.double_type);
  p.set_string(kOfxParamPropDefaultCoordinateSystem, kOfxParamCoordinatesCanonical);
  p.set_doubles(kOfxParamPropDefault, {d.value[0], d.value[1]});
  return p;
}

PropertySet ParamDefiner::add(const Double3DParam& d) const {
  PropertySet p = define(kOfxParamTypeDouble3D, d.name, d.label, d.hint);
  const DoubleRange& r = d.range;
  p.set_doubles(kOfxParamPropDefault, {d.value[0], d.value[1], d.value[2]});
  p.set_doubles(kOfxParamPropMin, {r.min, r.min, r.min});
  p.set_doubles(kOfxParamPropMax, {r.max, r.max, r.max});
  p.set_doubles(kOfxParamPropDisplayMin, {r.display_min, r.display_min, r.display_min});
  p.set_doubles(kOfxParamPropDisplayMax, {r.display_max, r.display_max, r.display_max});
  p.set_strings(kOfxParamPropDimensionLabel, {"x", "y", "z"});
  return p;
}

PropertySet ParamDefiner::add(const RgbParam& d) const {
  PropertySet p = define(kOfxParamTypeRGB, d.name, d.label, d.hint);
  p.set_doubles(kOfxParamPropDefault, {d.value[0], d.value[1], d.value[2]});
  return p;
}

ParamValues::ParamValues(OfxParamSetHandle set, OfxTime time) : set_(set), time_(time) {
  if (!set) throw HostError(kOfxStatErrBadHandle, "the host gave a null parameter set");
}

OfxParamHandle ParamValues::handle(const std::string& name) const {
  OfxParamHandle h = nullptr;
  check(param_suite().paramGetHandle(set_, name.c_str(), &h, nullptr), "paramGetHandle", name);
  if (!h) throw HostError(kOfxStatErrBadHandle, "parameter " + name + ": null handle");
  return h;
}

int ParamValues::get_int(const std::string& name) const {
  int v = 0;
  check(param_suite().paramGetValueAtTime(handle(name), time_, &v), "paramGetValueAtTime", name);
  return v;
}

std::array<double, 3> ParamValues::get_double3(const std::string& name) const {
  std::array<double, 3> v{};
  check(param_suite().paramGetValueAtTime(handle(name), time_, &v[0], &v[1], &v[2]),
        "paramGetValueAtTime", name);
  return v;
}

double ParamValues::get(const DoubleParam& p) const {
  double v = 0;
  check(param_suite().paramGetValueAtTime(handle(p.name), time_, &v), "paramGetValueAtTime",
        p.name);
  return within(v, p.range.min, p.range.max, p.label);
}

int ParamValues::get(const IntParam& p) const {
  return int(within(get_int(p.name), p.min, p.max, p.label));
}

bool ParamValues::get(const BoolParam& p) const {
  return get_int(p.name) != 0;
}

int ParamValues::get(const ChoiceParam& p) const {
  const int v = get_int(p.name);
  if (v < 0 || v >= int(p.options.size()))
    throw_bad_input(fmt::format("{}: option {} does not exist (the menu has {})", p.label, v,
                                p.options.size()));
  return v;
}

std::string ParamValues::get(const StringParam& p) const {
  char* v = nullptr;
  check(param_suite().paramGetValueAtTime(handle(p.name), time_, &v), "paramGetValueAtTime",
        p.name);
  return v ? std::string(v) : std::string();
}

std::array<double, 2> ParamValues::get(const Double2DParam& p) const {
  std::array<double, 2> v{};
  check(param_suite().paramGetValueAtTime(handle(p.name), time_, &v[0], &v[1]),
        "paramGetValueAtTime", p.name);
  finite(v, p.label);
  return v;
}

std::array<double, 3> ParamValues::get(const Double3DParam& p) const {
  std::array<double, 3> v = get_double3(p.name);
  for (double x : v) within(x, p.range.min, p.range.max, p.label);
  return v;
}

std::array<double, 3> ParamValues::get(const RgbParam& p) const {
  std::array<double, 3> v = get_double3(p.name);
  finite(v, p.label);
  return v;
}

}  // namespace crease::ofx
