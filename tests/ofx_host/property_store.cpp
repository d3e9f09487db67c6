// SPDX-License-Identifier: Apache-2.0
#include "tests/ofx_host/property_store.h"

namespace crease::test::ofx_host {

std::size_t PropertyStore::Property::size() const {
  switch (type) {
    case Type::Int:
      return ints.size();
    case Type::Double:
      return doubles.size();
    case Type::String:
      return strings.size();
    case Type::Pointer:
      return pointers.size();
  }
  return 0;
}

void PropertyStore::set_ints(const std::string& name, std::vector<int> v) {
  const std::lock_guard lock(mutex_);
  props_[name] = Property{Type::Int, std::move(v), {}, {}, {}};
}
void PropertyStore::set_doubles(const std::string& name, std::vector<double> v) {
  const std::lock_guard lock(mutex_);
  props_[name] = Property{Type::Double, {}, std::move(v), {}, {}};
}
void PropertyStore::set_strings(const std::string& name, std::vector<std::string> v) {
  const std::lock_guard lock(mutex_);
  props_[name] = Property{Type::String, {}, {}, std::move(v), {}};
}
void PropertyStore::set_pointer(const std::string& name, void* v) {
  const std::lock_guard lock(mutex_);
  props_[name] = Property{Type::Pointer, {}, {}, {}, {v}};
}

bool PropertyStore::has(const std::string& name) const {
  const std::lock_guard lock(mutex_);
  return props_.count(name) > 0;
}

int PropertyStore::get_int(const std::string& name, int index) const {
  const std::lock_guard lock(mutex_);
  auto it = props_.find(name);
  return it != props_.end() && std::size_t(index) < it->second.ints.size()
             ? it->second.ints[std::size_t(index)]
             : 0;
}
std::vector<double> PropertyStore::get_numbers(const std::string& name) const {
  const std::lock_guard lock(mutex_);
  auto it = props_.find(name);
  if (it == props_.end()) return {};
  if (it->second.type == Type::Int) return {it->second.ints.begin(), it->second.ints.end()};
  return it->second.doubles;
}

double PropertyStore::get_double(const std::string& name, int index) const {
  const std::lock_guard lock(mutex_);
  auto it = props_.find(name);
  return it != props_.end() && std::size_t(index) < it->second.doubles.size()
             ? it->second.doubles[std::size_t(index)]
             : 0;
}
std::string PropertyStore::get_string(const std::string& name, int index) const {
  const std::lock_guard lock(mutex_);
  auto it = props_.find(name);
  return it != props_.end() && std::size_t(index) < it->second.strings.size()
             ? it->second.strings[std::size_t(index)]
             : std::string();
}
std::vector<std::string> PropertyStore::get_strings(const std::string& name) const {
  const std::lock_guard lock(mutex_);
  auto it = props_.find(name);
  return it != props_.end() ? it->second.strings : std::vector<std::string>{};
}
void* PropertyStore::get_pointer(const std::string& name) const {
  const std::lock_guard lock(mutex_);
  auto it = props_.find(name);
  return it != props_.end() && !it->second.pointers.empty() ? it->second.pointers[0] : nullptr;
}

OfxStatus PropertyStore::set(const char* name, Type type, int index, const void* value) {
  if (!name || index < 0) return kOfxStatErrBadIndex;
  const std::lock_guard lock(mutex_);
  auto [it, created] = props_.try_emplace(name);
  Property& p = it->second;
  if (created) p.type = type;
  if (p.type != type) return kOfxStatErrValue;
  const auto at = std::size_t(index);
  switch (type) {
    case Type::Int:
      if (p.ints.size() <= at) p.ints.resize(at + 1);
      p.ints[at] = *static_cast<const int*>(value);
      break;
    case Type::Double:
      if (p.doubles.size() <= at) p.doubles.resize(at + 1);
      p.doubles[at] = *static_cast<const double*>(value);
      break;
    case Type::String:
      if (p.strings.size() <= at) p.strings.resize(at + 1);
      p.strings[at] = *static_cast<const char* const*>(value);
      break;
    case Type::Pointer:
      if (p.pointers.size() <= at) p.pointers.resize(at + 1);
      p.pointers[at] = *static_cast<void* const*>(value);
      break;
  }
  return kOfxStatOK;
}

OfxStatus PropertyStore::get(const char* name, Type type, int index, void* value) {
  if (!name || !value) return kOfxStatErrBadHandle;
  const std::lock_guard lock(mutex_);
  auto it = props_.find(name);
  if (it == props_.end()) return kOfxStatErrUnknown;
  Property& p = it->second;
  if (p.type != type) return kOfxStatErrValue;
  if (index < 0 || std::size_t(index) >= p.size()) return kOfxStatErrBadIndex;
  const auto at = std::size_t(index);
  switch (type) {
    case Type::Int:
      *static_cast<int*>(value) = p.ints[at];
      break;
    case Type::Double:
      *static_cast<double*>(value) = p.doubles[at];
      break;
    case Type::String:
      // Stable until the property is set again: std::map nodes do not move.
      *static_cast<char**>(value) = p.strings[at].data();
      break;
    case Type::Pointer:
      *static_cast<void**>(value) = p.pointers[at];
      break;
  }
  return kOfxStatOK;
}

OfxStatus PropertyStore::dimension(const char* name, int* count) {
  const std::lock_guard lock(mutex_);
  auto it = props_.find(name);
  if (it == props_.end()) return kOfxStatErrUnknown;
  *count = int(it->second.size());
  return kOfxStatOK;
}

OfxStatus PropertyStore::reset(const char* name) {
  const std::lock_guard lock(mutex_);
  return props_.count(name) ? kOfxStatOK : kOfxStatErrUnknown;
}

namespace {

using T = PropertyStore::Type;
PropertyStore* store(OfxPropertySetHandle h) {
  return PropertyStore::from(h);
}

template <class V, T type>
OfxStatus set_one(OfxPropertySetHandle h, const char* name, int index, V value) {
  if (!h) return kOfxStatErrBadHandle;
  return store(h)->set(name, type, index, &value);
}
template <class V, T type>
OfxStatus set_n(OfxPropertySetHandle h, const char* name, int count, const V* values) {
  if (!h) return kOfxStatErrBadHandle;
  for (int i = 0; i < count; ++i)
    if (OfxStatus s = store(h)->set(name, type, i, &values[i]); s != kOfxStatOK) return s;
  return kOfxStatOK;
}
template <class V, T type>
OfxStatus get_one(OfxPropertySetHandle h, const char* name, int index, V* value) {
  if (!h) return kOfxStatErrBadHandle;
  return store(h)->get(name, type, index, value);
}
template <class V, T type>
OfxStatus get_n(OfxPropertySetHandle h, const char* name, int count, V* values) {
  if (!h) return kOfxStatErrBadHandle;
  for (int i = 0; i < count; ++i)
    if (OfxStatus s = store(h)->get(name, type, i, &values[i]); s != kOfxStatOK) return s;
  return kOfxStatOK;
}

OfxStatus prop_reset(OfxPropertySetHandle h, const char* name) {
  return h ? store(h)->reset(name) : kOfxStatErrBadHandle;
}
OfxStatus prop_dimension(OfxPropertySetHandle h, const char* name, int* count) {
  return h && count ? store(h)->dimension(name, count) : kOfxStatErrBadHandle;
}

// A pointer property's value is void*; a string's is const char* (set) or char* (get).
const OfxPropertySuiteV1 kSuite{set_one<void*, T::Pointer>,
                                set_one<const char*, T::String>,
                                set_one<double, T::Double>,
                                set_one<int, T::Int>,
                                set_n<void*, T::Pointer>,
                                set_n<const char*, T::String>,
                                set_n<double, T::Double>,
                                set_n<int, T::Int>,
                                get_one<void*, T::Pointer>,
                                get_one<char*, T::String>,
                                get_one<double, T::Double>,
                                get_one<int, T::Int>,
                                get_n<void*, T::Pointer>,
                                get_n<char*, T::String>,
                                get_n<double, T::Double>,
                                get_n<int, T::Int>,
                                prop_reset,
                                prop_dimension};

}  // namespace

const OfxPropertySuiteV1* property_suite() {
  return &kSuite;
}

}  // namespace crease::test::ofx_host
