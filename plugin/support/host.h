// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "plugin/abi/ofx_core.h"
#include "plugin/abi/ofx_image_effect.h"
#include "plugin/abi/ofx_param.h"

namespace crease::ofx {

/// The host's suites, fetched once at Load. The first three are required: a host without them
/// cannot run an image effect. The others are optional and null when the host lacks them.
struct Suites {
  const OfxPropertySuiteV1* property = nullptr;
  const OfxImageEffectSuiteV1* effect = nullptr;
  const OfxParameterSuiteV1* param = nullptr;
  const OfxMultiThreadSuiteV1* thread = nullptr;  ///< absent: the nodes' own (TBB) threads
  const OfxMessageSuiteV1* message = nullptr;     ///< absent: messages go to stderr
};

/// What the host says it can do that changes what the nodes declare or do (its property set,
/// read at Load). Missing properties read as the specification's defaults.
struct HostCapabilities {
  bool background = false;  ///< a render farm host, with no user to interact with: no previews
  std::vector<std::string> contexts, components;  ///< empty: the host does not say

  bool has_context(const char* context) const;
  bool has_component(const char* component) const;
};

/// Keeps the host that setHost (or OfxSetHost) handed over.
void set_host(OfxHost* host);
/// Fetches the suites and reads the capabilities. Throws HostError with
/// kOfxStatErrMissingHostFeature naming a required suite the host lacks.
void load_host();
void unload_host();
/// The loaded suites; throws HostError when Load has not succeeded.
const Suites& suites();
const HostCapabilities& host_capabilities();

/// Shows `text` to the user through the message suite (to stderr without one), for `handle`
/// (an effect instance or descriptor; null for the plug-in as a whole). Never throws.
void post_message(void* handle, const char* type, const std::string& text) noexcept;

}  // namespace crease::ofx
