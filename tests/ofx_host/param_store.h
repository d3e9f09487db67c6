// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "plugin/abi/ofx_param.h"
#include "tests/ofx_host/property_store.h"

namespace crease::test::ofx_host {

/// One parameter: its type, its properties (set by the plug-in when it defines it) and its
/// value (numbers, one per dimension, or text). Values do not animate: the test host has one.
struct Param {
  std::string type;
  PropertyStore props;
  std::vector<double> values;
  std::string text;
  int dimensions() const;
};

/// A descriptor's or an instance's parameters. An instance's start as copies of the
/// descriptor's, at their defaults.
class ParamStore {
 public:
  OfxParamSetHandle handle() { return reinterpret_cast<OfxParamSetHandle>(this); }
  static ParamStore* from(OfxParamSetHandle h) { return reinterpret_cast<ParamStore*>(h); }

  OfxStatus define(const char* type, const char* name, OfxPropertySetHandle* props);
  Param* find(const std::string& name);
  /// A copy of `descriptor`'s parameters with their default values.
  void instantiate(ParamStore& descriptor);
  const std::map<std::string, std::unique_ptr<Param>>& params() const { return params_; }
  /// The names in the order the plug-in defined them.
  const std::vector<std::string>& order() const { return order_; }
  PropertyStore& properties() { return props_; }

 private:
  std::map<std::string, std::unique_ptr<Param>> params_;
  std::vector<std::string> order_;
  PropertyStore props_;
};

/// The parameter suite over ParamStore (the value getters and setters; keys are not supported).
const OfxParameterSuiteV1* parameter_suite();

}  // namespace crease::test::ofx_host
