// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/host.h"

#include <algorithm>
#include <cstdio>

#include "plugin/support/properties.h"
#include "plugin/support/status.h"

namespace crease::ofx {
namespace {

OfxHost* g_host = nullptr;
Suites g_suites;
HostCapabilities g_capabilities;
bool g_loaded = false;

const void* fetch(const char* name, int version) {
  return g_host->fetchSuite ? g_host->fetchSuite(g_host->host, name, version) : nullptr;
}

template <class Suite>
const Suite* required(const char* name, int version) {
  const void* suite = fetch(name, version);
  if (!suite)
    throw HostError(kOfxStatErrMissingHostFeature,
                    std::string("the host does not provide the ") + name + " (version " +
                        std::to_string(version) + "), which every Crease node needs");
  return static_cast<const Suite*>(suite);
}

HostCapabilities read_capabilities(OfxPropertySetHandle handle) {
  HostCapabilities c;
  if (!handle) return c;
  const PropertySet host(handle);
  c.background = host.get_int_or(kOfxImageEffectHostPropIsBackground, 0) != 0;
  c.contexts = host.get_strings_or_empty(kOfxImageEffectPropSupportedContexts);
  c.components = host.get_strings_or_empty(kOfxImageEffectPropSupportedComponents);
  return c;
}

// A suite whose members the nodes call must have them all: a host that fills a table partly
// would otherwise crash the first call.
template <class Suite>
void require_members(const Suite* suite, const char* name) {
  const auto* members = reinterpret_cast<void* const*>(suite);
  for (std::size_t i = 0; i < sizeof(Suite) / sizeof(void*); ++i)
    if (!members[i])
      throw HostError(
          kOfxStatErrMissingHostFeature,
          std::string("the host's ") + name + " lacks function " + std::to_string(i + 1));
}

bool listed(const std::vector<std::string>& list, const char* value) {
  // A host that does not say is taken to support the value: the specification's behaviour.
  return list.empty() || std::find(list.begin(), list.end(), value) != list.end();
}

}  // namespace

bool HostCapabilities::has_context(const char* context) const {
  return listed(contexts, context);
}
bool HostCapabilities::has_component(const char* component) const {
  return listed(components, component);
}

void set_host(OfxHost* host) {
  g_host = host;
}

void load_host() {
  g_loaded = false;
  if (!g_host)
    throw HostError(kOfxStatErrMissingHostFeature, "the host called Load before setHost");
  Suites s;
  // The message suite first, so the missing-suite errors below can be shown.
  s.message = static_cast<const OfxMessageSuiteV1*>(fetch(kOfxMessageSuite, 1));
  g_suites.message = s.message;
  s.property = required<OfxPropertySuiteV1>(kOfxPropertySuite, 1);
  s.effect = required<OfxImageEffectSuiteV1>(kOfxImageEffectSuite, 1);
  s.param = required<OfxParameterSuiteV1>(kOfxParameterSuite, 1);
  s.thread = static_cast<const OfxMultiThreadSuiteV1*>(fetch(kOfxMultiThreadSuite, 1));
  require_members(s.property, kOfxPropertySuite);
  require_members(s.effect, kOfxImageEffectSuite);
  // Of the parameter suite the nodes call the definition and the value getters.
  if (!s.param->paramDefine || !s.param->paramGetHandle || !s.param->paramGetValueAtTime)
    throw HostError(kOfxStatErrMissingHostFeature,
                    "the host's OfxParameterSuite lacks paramDefine, paramGetHandle or "
                    "paramGetValueAtTime");
  g_suites = s;
  g_loaded = true;  // the capabilities are read through the property suite
  try {
    g_capabilities = read_capabilities(g_host->host);
  } catch (...) {
    g_loaded = false;
    throw;
  }
}

void unload_host() {
  g_loaded = false;
  g_suites = {};
}

const Suites& suites() {
  if (!g_loaded)
    throw HostError(kOfxStatErrMissingHostFeature,
                    "the host sent an action before a successful Load");
  return g_suites;
}

const HostCapabilities& host_capabilities() {
  return g_capabilities;
}

void post_message(void* handle, const char* type, const std::string& text) noexcept {
  const OfxMessageSuiteV1* m = g_suites.message;
  if (m && m->message && m->message(handle, type, nullptr, "%s", text.c_str()) == kOfxStatOK)
    return;
  std::fprintf(stderr, "Crease: %s\n", text.c_str());
}

}  // namespace crease::ofx
