// SPDX-License-Identifier: Apache-2.0
#include "tests/ofx_host/host_state.h"

#include <cstdlib>
#include <cstring>

namespace crease::test::ofx_host {
namespace {

OfxStatus memory_alloc(void*, std::size_t n, void** data) {
  if (!data) return kOfxStatErrBadHandle;
  *data = std::malloc(n);
  return *data || n == 0 ? kOfxStatOK : kOfxStatErrMemory;
}
OfxStatus memory_free(void* data) {
  std::free(data);
  return kOfxStatOK;
}
const OfxMemorySuiteV1 kMemory{memory_alloc, memory_free};

}  // namespace

RenderContext*& current_render() {
  thread_local RenderContext* context = nullptr;
  return context;
}

HostState& host_state() {
  static HostState state;
  return state;
}

const OfxMemorySuiteV1* memory_suite() {
  return &kMemory;
}

const void* fetch_suite(OfxPropertySetHandle, const char* name, int version) {
  if (!name || host_state().missing_suites.count(name)) return nullptr;
  const std::string n = name;
  if (n == kOfxPropertySuite && version == 1) return property_suite();
  if (n == kOfxImageEffectSuite && version == 1) return image_effect_suite();
  if (n == kOfxParameterSuite && version == 1) return parameter_suite();
  if (n == kOfxMemorySuite && version == 1) return memory_suite();
  if (n == kOfxMultiThreadSuite && version == 1) return multithread_suite();
  if (n == kOfxMessageSuite && version == 1) return message_suite_v1();
  if (n == kOfxMessageSuite && version == 2) return message_suite_v2();
  return nullptr;
}

}  // namespace crease::test::ofx_host
