// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/properties.h"

#include "plugin/support/host.h"
#include "plugin/support/status.h"

namespace crease::ofx {
namespace {

const OfxPropertySuiteV1& props() {
  return *suites().property;
}

// A property the host does not have, or an index past its values: the *_or getters' fallback.
bool absent(OfxStatus status) {
  return status == kOfxStatErrUnknown || status == kOfxStatErrBadIndex;
}

}  // namespace

PropertySet::PropertySet(OfxPropertySetHandle handle) : handle_(handle) {
  if (!handle) throw HostError(kOfxStatErrBadHandle, "the host gave a null property set");
}

int PropertySet::get_int(const char* name, int index) const {
  int v = 0;
  check(props().propGetInt(handle_, name, index, &v), "propGetInt", name);
  return v;
}

double PropertySet::get_double(const char* name, int index) const {
  double v = 0;
  check(props().propGetDouble(handle_, name, index, &v), "propGetDouble", name);
  return v;
}

std::string PropertySet::get_string(const char* name, int index) const {
  char* v = nullptr;
  check(props().propGetString(handle_, name, index, &v), "propGetString", name);
  return v ? std::string(v) : std::string();
}

void* PropertySet::get_pointer(const char* name, int index) const {
  void* v = nullptr;
  check(props().propGetPointer(handle_, name, index, &v), "propGetPointer", name);
  return v;
}

int PropertySet::dimension(const char* name) const {
  int n = 0;
  check(props().propGetDimension(handle_, name, &n), "propGetDimension", name);
  return n;
}

int PropertySet::get_int_or(const char* name, int fallback, int index) const {
  int v = 0;
  OfxStatus s = props().propGetInt(handle_, name, index, &v);
  if (absent(s)) return fallback;
  check(s, "propGetInt", name);
  return v;
}

double PropertySet::get_double_or(const char* name, double fallback, int index) const {
  double v = 0;
  OfxStatus s = props().propGetDouble(handle_, name, index, &v);
  if (absent(s)) return fallback;
  check(s, "propGetDouble", name);
  return v;
}

std::string PropertySet::get_string_or(const char* name, const std::string& fallback,
                                       int index) const {
  char* v = nullptr;
  OfxStatus s = props().propGetString(handle_, name, index, &v);
  if (absent(s)) return fallback;
  check(s, "propGetString", name);
  return v ? std::string(v) : std::string();
}

std::vector<std::string> PropertySet::get_strings_or_empty(const char* name) const {
  int n = 0;
  OfxStatus s = props().propGetDimension(handle_, name, &n);
  if (absent(s)) return {};
  check(s, "propGetDimension", name);
  std::vector<std::string> values;
  for (int i = 0; i < n; ++i) values.push_back(get_string(name, i));
  return values;
}

void PropertySet::set_int(const char* name, int value, int index) const {
  check(props().propSetInt(handle_, name, index, value), "propSetInt", name);
}

void PropertySet::set_double(const char* name, double value, int index) const {
  check(props().propSetDouble(handle_, name, index, value), "propSetDouble", name);
}

void PropertySet::set_string(const char* name, const std::string& value, int index) const {
  check(props().propSetString(handle_, name, index, value.c_str()), "propSetString", name);
}

void PropertySet::set_pointer(const char* name, void* value, int index) const {
  check(props().propSetPointer(handle_, name, index, value), "propSetPointer", name);
}

void PropertySet::set_strings(const char* name, std::initializer_list<const char*> values) const {
  int i = 0;
  for (const char* v : values)
    check(props().propSetString(handle_, name, i++, v), "propSetString", name);
}

void PropertySet::set_strings(const char* name, const std::vector<std::string>& values) const {
  int i = 0;
  for (const std::string& v : values)
    check(props().propSetString(handle_, name, i++, v.c_str()), "propSetString", name);
}

void PropertySet::set_doubles(const char* name, std::initializer_list<double> values) const {
  int i = 0;
  for (double v : values)
    check(props().propSetDouble(handle_, name, i++, v), "propSetDouble", name);
}

}  // namespace crease::ofx
