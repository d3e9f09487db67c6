// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "plugin/abi/ofx_core.h"

namespace crease::ofx {

/// Typed access to one of the host's property sets through the property suite. Every call's
/// status is checked: a failure throws HostError naming the property. The *_or getters are for
/// properties a host may lack (older or sloppy hosts): they return `fallback` when the host
/// reports the property unknown or the index out of range.
class PropertySet {
 public:
  PropertySet() = default;
  explicit PropertySet(OfxPropertySetHandle handle);

  OfxPropertySetHandle handle() const { return handle_; }
  explicit operator bool() const { return handle_ != nullptr; }

  int get_int(const char* name, int index = 0) const;
  double get_double(const char* name, int index = 0) const;
  std::string get_string(const char* name, int index = 0) const;
  void* get_pointer(const char* name, int index = 0) const;
  int dimension(const char* name) const;

  int get_int_or(const char* name, int fallback, int index = 0) const;
  double get_double_or(const char* name, double fallback, int index = 0) const;
  std::string get_string_or(const char* name, const std::string& fallback, int index = 0) const;
  /// Every value of a string property (empty when the host lacks it).
  std::vector<std::string> get_strings_or_empty(const char* name) const;
  template <std::size_t N>
  std::array<double, N> get_doubles(const char* name) const {
    std::array<double, N> v{};
    for (std::size_t i = 0; i < N; ++i) v[i] = get_double(name, int(i));
    return v;
  }

  void set_int(const char* name, int value, int index = 0) const;
  void set_double(const char* name, double value, int index = 0) const;
  void set_string(const char* name, const std::string& value, int index = 0) const;
  void set_pointer(const char* name, void* value, int index = 0) const;
  void set_strings(const char* name, std::initializer_list<const char*> values) const;
  void set_strings(const char* name, const std::vector<std::string>& values) const;
  void set_doubles(const char* name, std::initializer_list<double> values) const;

 private:
  OfxPropertySetHandle handle_ = nullptr;
};

}  // namespace crease::ofx
