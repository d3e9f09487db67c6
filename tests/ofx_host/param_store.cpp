// SPDX-License-Identifier: Apache-2.0
#include "tests/ofx_host/param_store.h"

#include <cstdarg>

namespace crease::test::ofx_host {

int Param::dimensions() const {
  if (type == kOfxParamTypeDouble2D) return 2;
  if (type == kOfxParamTypeDouble3D || type == kOfxParamTypeRGB) return 3;
  if (type == "OfxParamTypeRGBA") return 4;
  return 1;
}

OfxStatus ParamStore::define(const char* type, const char* name, OfxPropertySetHandle* props) {
  if (!type || !name) return kOfxStatErrBadHandle;
  if (params_.count(name)) return kOfxStatErrExists;
  auto p = std::make_unique<Param>();
  p->type = type;
  p->props.set_strings(kOfxParamPropType, {type});
  p->props.set_strings(kOfxPropName, {name});
  if (props) *props = p->props.handle();
  params_[name] = std::move(p);
  order_.emplace_back(name);
  return kOfxStatOK;
}

Param* ParamStore::find(const std::string& name) {
  auto it = params_.find(name);
  return it == params_.end() ? nullptr : it->second.get();
}

void ParamStore::instantiate(ParamStore& descriptor) {
  for (auto& [name, d] : descriptor.params_) {
    auto p = std::make_unique<Param>();
    p->type = d->type;
    p->props.set_strings(kOfxParamPropType, {d->type});
    p->props.set_strings(kOfxPropName, {name});
    const int n = d->dimensions();
    if (d->type == kOfxParamTypeString) {
      p->text = d->props.get_string(kOfxParamPropDefault);
    } else if (d->type == kOfxParamTypeDouble || n > 1) {
      for (int i = 0; i < n; ++i) p->values.push_back(d->props.get_double(kOfxParamPropDefault, i));
    } else {
      p->values.push_back(d->props.get_int(kOfxParamPropDefault));
    }
    params_[name] = std::move(p);
  }
}

namespace {

Param* param(OfxParamHandle h) {
  return reinterpret_cast<Param*>(h);
}

bool is_integer(const Param& p) {
  return p.type == kOfxParamTypeInteger || p.type == kOfxParamTypeBoolean ||
         p.type == kOfxParamTypeChoice;
}

// Writes the value into the pointers the caller passed, typed as the specification says.
OfxStatus read_value(const Param& p, va_list args) {
  if (p.type == kOfxParamTypeString) {
    *va_arg(args, char**) = const_cast<char*>(p.text.c_str());
    return kOfxStatOK;
  }
  if (is_integer(p)) {
    *va_arg(args, int*) = int(p.values.at(0));
    return kOfxStatOK;
  }
  for (double v : p.values) *va_arg(args, double*) = v;
  return kOfxStatOK;
}

OfxStatus get_value(OfxParamHandle h, ...) {
  if (!h) return kOfxStatErrBadHandle;
  va_list args;
  va_start(args, h);
  const OfxStatus s = read_value(*param(h), args);
  va_end(args);
  return s;
}

OfxStatus get_value_at(OfxParamHandle h, OfxTime time, ...) {
  if (!h) return kOfxStatErrBadHandle;
  va_list args;
  va_start(args, time);
  const OfxStatus s = read_value(*param(h), args);
  va_end(args);
  return s;
}

OfxStatus unsupported_value(OfxParamHandle, ...) {
  return kOfxStatErrUnsupported;
}
OfxStatus unsupported_value_at(OfxParamHandle, OfxTime, ...) {
  return kOfxStatErrUnsupported;
}
OfxStatus unsupported_integral(OfxParamHandle, OfxTime, OfxTime, ...) {
  return kOfxStatErrUnsupported;
}

OfxStatus define(OfxParamSetHandle set, const char* type, const char* name,
                 OfxPropertySetHandle* props) {
  return set ? ParamStore::from(set)->define(type, name, props) : kOfxStatErrBadHandle;
}

OfxStatus get_handle(OfxParamSetHandle set, const char* name, OfxParamHandle* handle,
                     OfxPropertySetHandle* props) {
  if (!set || !name || !handle) return kOfxStatErrBadHandle;
  Param* p = ParamStore::from(set)->find(name);
  if (!p) return kOfxStatErrUnknown;
  *handle = reinterpret_cast<OfxParamHandle>(p);
  if (props) *props = p->props.handle();
  return kOfxStatOK;
}

OfxStatus set_properties(OfxParamSetHandle set, OfxPropertySetHandle* props) {
  if (!set || !props) return kOfxStatErrBadHandle;
  *props = ParamStore::from(set)->properties().handle();
  return kOfxStatOK;
}

OfxStatus param_properties(OfxParamHandle h, OfxPropertySetHandle* props) {
  if (!h || !props) return kOfxStatErrBadHandle;
  *props = param(h)->props.handle();
  return kOfxStatOK;
}

OfxStatus num_keys(OfxParamHandle, unsigned int* n) {
  *n = 0;
  return kOfxStatOK;
}
OfxStatus key_time(OfxParamHandle, unsigned int, OfxTime*) {
  return kOfxStatErrBadIndex;
}
OfxStatus key_index(OfxParamHandle, OfxTime, int, int*) {
  return kOfxStatFailed;
}
OfxStatus delete_key(OfxParamHandle, OfxTime) {
  return kOfxStatErrBadIndex;
}
OfxStatus delete_all_keys(OfxParamHandle) {
  return kOfxStatOK;
}
OfxStatus copy(OfxParamHandle, OfxParamHandle, OfxTime, const OfxRangeD*) {
  return kOfxStatErrUnsupported;
}
OfxStatus edit_begin(OfxParamSetHandle, const char*) {
  return kOfxStatOK;
}
OfxStatus edit_end(OfxParamSetHandle) {
  return kOfxStatOK;
}

const OfxParameterSuiteV1 kSuite{define,
                                 get_handle,
                                 set_properties,
                                 param_properties,
                                 get_value,
                                 get_value_at,
                                 unsupported_value_at,
                                 unsupported_integral,
                                 unsupported_value,
                                 unsupported_value_at,
                                 num_keys,
                                 key_time,
                                 key_index,
                                 delete_key,
                                 delete_all_keys,
                                 copy,
                                 edit_begin,
                                 edit_end};

}  // namespace

const OfxParameterSuiteV1* parameter_suite() {
  return &kSuite;
}

}  // namespace crease::test::ofx_host
