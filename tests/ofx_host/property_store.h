// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "plugin/abi/ofx_core.h"

namespace crease::test::ofx_host {

using namespace crease::ofx;

/// One of the test host's property sets: typed, multi-valued properties as the specification
/// describes them. A value read with the wrong type fails with kOfxStatErrValue, an unknown
/// property with kOfxStatErrUnknown and an index past its values with kOfxStatErrBadIndex, so a
/// plug-in that reads a property wrongly fails here as in a strict host. Setting creates the
/// property (the host pre-declares what it gives; out-arguments are the plug-in's to set).
class PropertyStore {
 public:
  enum class Type { Int, Double, String, Pointer };

  OfxPropertySetHandle handle() { return reinterpret_cast<OfxPropertySetHandle>(this); }
  static PropertyStore* from(OfxPropertySetHandle h) { return reinterpret_cast<PropertyStore*>(h); }

  // The host's side (no status: the host knows what it sets).
  void set_ints(const std::string& name, std::vector<int> v);
  void set_doubles(const std::string& name, std::vector<double> v);
  void set_strings(const std::string& name, std::vector<std::string> v);
  void set_pointer(const std::string& name, void* v);
  bool has(const std::string& name) const;
  int get_int(const std::string& name, int index = 0) const;  ///< 0 when absent
  double get_double(const std::string& name, int index = 0) const;
  std::string get_string(const std::string& name, int index = 0) const;
  std::vector<std::string> get_strings(const std::string& name) const;
  /// A numeric property's values, int or double, as doubles (empty when absent).
  std::vector<double> get_numbers(const std::string& name) const;
  void* get_pointer(const std::string& name) const;

  // The suite's side.
  OfxStatus set(const char* name, Type type, int index, const void* value);
  OfxStatus get(const char* name, Type type, int index, void* value);
  OfxStatus dimension(const char* name, int* count);
  OfxStatus reset(const char* name);

 private:
  struct Property {
    Type type = Type::Int;
    std::vector<int> ints;
    std::vector<double> doubles;
    std::vector<std::string> strings;
    std::vector<void*> pointers;
    std::size_t size() const;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Property> props_;
};

/// The property suite over PropertyStore.
const OfxPropertySuiteV1* property_suite();

}  // namespace crease::test::ofx_host
