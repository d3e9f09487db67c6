// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cfloat>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "plugin/abi/ofx_param.h"
#include "plugin/support/properties.h"

namespace crease::ofx {

/// How a double parameter is shown and bounded (OfxParamPropMin/Max and the slider's range).
struct DoubleRange {
  double min = -DBL_MAX, max = DBL_MAX;
  double display_min = 0, display_max = 1;
};

// One declaration per parameter: its script name (`name`, also what the effect reads it by),
// label, hint, default and bounds. An effect keeps its parameters as constants of these types
// (its parameter table), defines them with ParamDefiner::add and reads them with
// ParamValues::get, which returns the parameter type's value. The strings live as long as the
// declaration: the host may keep the pointers, so tables are namespace-scope constants or
// function-local statics.

/// A plain double (kOfxParamTypeDouble, kOfxParamDoubleTypePlain).
struct DoubleParam {
  std::string name, label, hint;
  double value;
  DoubleRange range;
};

/// An integer; its slider runs from `min` to `display_max`.
struct IntParam {
  std::string name, label, hint;
  int value, min, max, display_max;
};

struct BoolParam {
  std::string name, label, hint;
  bool value;
};

/// A menu; its value is the chosen option's index (0-based).
struct ChoiceParam {
  std::string name, label, hint;
  std::vector<std::string> options;
  int value;
};

/// A text field, or a file chooser (`file_path`: the file must exist); empty by default.
struct StringParam {
  std::string name, label, hint;
  bool file_path;
};

/// A 2D value; kOfxParamDoubleTypeXY makes it an offset in canonical coordinates that hosts
/// scale and let the user drag in the viewer.
struct Double2DParam {
  std::string name, label, hint;
  std::array<double, 2> value;
  const char* double_type;
};

/// A 3D vector (dimension labels x, y, z), each component bounded by `range`.
struct Double3DParam {
  std::string name, label, hint;
  std::array<double, 3> value;
  DoubleRange range;
};

/// An RGB colour.
struct RgbParam {
  std::string name, label, hint;
  std::array<double, 3> value;
};

/// A page of the host's controls (kOfxParamTypePage, a tab): the parameters defined on it.
struct PageParam {
  std::string name, label;
};

/// The page of a node's parameters that need no page of their own.
extern const PageParam kControlsPage;

/// A group of parameters (kOfxParamTypeGroup) that hosts show together under its label, such as
/// one light's.
struct GroupParam {
  std::string name, label, hint;
};

/// Defines parameters on an effect descriptor (Describe/DescribeInContext), in the order of the
/// calls (hosts show them so). Each call returns the new parameter's property set for anything
/// further; every host call is checked. A definer may put what it defines on a page and in a
/// group: page() and group() return such definers.
class ParamDefiner {
 public:
  explicit ParamDefiner(OfxParamSetHandle set);

  /// Defines a page; what the returned definer defines is on it (kOfxParamPropPageChild, in
  /// order), a group's members too, since hosts that show pages but not groups need them listed.
  ParamDefiner page(const PageParam& p) const;
  /// Defines a group (on this definer's page); what the returned definer defines is in it
  /// (kOfxParamPropParent) and on the same page.
  ParamDefiner group(const GroupParam& g) const;

  PropertySet add(const DoubleParam& p) const;
  PropertySet add(const IntParam& p) const;
  PropertySet add(const BoolParam& p) const;
  PropertySet add(const ChoiceParam& p) const;
  PropertySet add(const StringParam& p) const;
  PropertySet add(const Double2DParam& p) const;
  PropertySet add(const Double3DParam& p) const;
  PropertySet add(const RgbParam& p) const;

 private:
  /// A page's property set and how many children it has so far (shared by the definers on it).
  struct Page {
    PropertySet props;
    std::shared_ptr<int> children;
  };
  ParamDefiner(OfxParamSetHandle set, Page page, std::string parent);
  PropertySet define(const char* type, const std::string& name, const std::string& label,
                     const std::string& hint) const;
  OfxParamSetHandle set_;
  Page page_;           ///< null props: no page
  std::string parent_;  ///< the group; empty: none
};

/// Reads an instance's parameter values at one time (paramGetValueAtTime, as render actions
/// must). Throws HostError naming a parameter the host does not have or cannot read, and a
/// BadInput Error (nodes/error.h) naming its label when the value is outside the declared bounds
/// (doubles, integers, each component of a 3D vector), a menu index is not one of the options,
/// or a 2D value or a colour is not finite: hosts need not enforce the bounds themselves.
class ParamValues {
 public:
  ParamValues(OfxParamSetHandle set, OfxTime time);

  double get(const DoubleParam& p) const;
  int get(const IntParam& p) const;
  bool get(const BoolParam& p) const;
  /// The chosen option's index.
  int get(const ChoiceParam& p) const;
  std::string get(const StringParam& p) const;
  std::array<double, 2> get(const Double2DParam& p) const;
  std::array<double, 3> get(const Double3DParam& p) const;
  std::array<double, 3> get(const RgbParam& p) const;

 private:
  OfxParamHandle handle(const std::string& name) const;
  int get_int(const std::string& name) const;
  std::array<double, 3> get_double3(const std::string& name) const;
  OfxParamSetHandle set_;
  OfxTime time_;
};

}  // namespace crease::ofx
