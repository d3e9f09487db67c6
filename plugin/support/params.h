// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cfloat>
#include <initializer_list>
#include <string>

#include "plugin/abi/ofx_param.h"
#include "plugin/support/properties.h"

namespace crease::ofx {

/// How a double parameter is shown and bounded (OfxParamPropMin/Max and the slider's range).
struct DoubleRange {
  double min = -DBL_MAX, max = DBL_MAX;
  double display_min = 0, display_max = 1;
};

/// Defines parameters on an effect descriptor (Describe/DescribeInContext). Each call returns
/// the new parameter's property set for anything further; every host call is checked.
class ParamDefiner {
 public:
  explicit ParamDefiner(OfxParamSetHandle set);

  PropertySet add_double(const char* name, const char* label, const char* hint, double value,
                         const DoubleRange& range,
                         const char* double_type = kOfxParamDoubleTypePlain);
  PropertySet add_int(const char* name, const char* label, const char* hint, int value, int min,
                      int max, int display_max);
  PropertySet add_bool(const char* name, const char* label, const char* hint, bool value);
  /// A menu; its value is the chosen option's index (0-based).
  PropertySet add_choice(const char* name, const char* label, const char* hint,
                         std::initializer_list<const char*> options, int value);
  /// A text field, or a file chooser (`file_path`).
  PropertySet add_string(const char* name, const char* label, const char* hint, bool file_path);
  /// A 2D value; kOfxParamDoubleTypeXY makes it an offset in canonical coordinates that hosts
  /// scale and let the user drag in the viewer.
  PropertySet add_double2d(const char* name, const char* label, const char* hint,
                           std::array<double, 2> value, const char* double_type);
  PropertySet add_double3d(const char* name, const char* label, const char* hint,
                           std::array<double, 3> value, const DoubleRange& range);
  PropertySet add_rgb(const char* name, const char* label, const char* hint,
                      std::array<double, 3> value);

 private:
  PropertySet define(const char* type, const char* name, const char* label, const char* hint);
  OfxParamSetHandle set_;
};

/// Reads an instance's parameter values at one time (paramGetValueAtTime, as render actions
/// must). Throws HostError naming a parameter the host does not have or cannot read.
class ParamValues {
 public:
  ParamValues(OfxParamSetHandle set, OfxTime time);

  double get_double(const char* name) const;
  int get_int(const char* name) const;
  bool get_bool(const char* name) const;
  int get_choice(const char* name) const;
  std::string get_string(const char* name) const;
  std::array<double, 2> get_double2d(const char* name) const;
  /// A Double3D or an RGB parameter.
  std::array<double, 3> get_double3d(const char* name) const;

 private:
  OfxParamHandle handle(const char* name) const;
  OfxParamSetHandle set_;
  OfxTime time_;
};

}  // namespace crease::ofx
