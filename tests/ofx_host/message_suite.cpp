// SPDX-License-Identifier: Apache-2.0
// The test host's message suite (versions 1 and 2): every message is kept, as "TYPE: text", for
// tests to look at.
#include <cstdarg>
#include <cstdio>
#include <vector>

#include "tests/ofx_host/host_state.h"

namespace crease::test::ofx_host {
namespace {

OfxStatus record(const char* type, const char* format, va_list args) {
  if (!format) return kOfxStatErrBadHandle;
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::vector<char> text(std::size_t(n > 0 ? n : 0) + 1);
  std::vsnprintf(text.data(), text.size(), format, args);
  const std::lock_guard lock(host_state().mutex);
  host_state().messages.push_back(std::string(type ? type : "?") + ": " + text.data());
  return kOfxStatOK;
}

OfxStatus message(void*, const char* type, const char*, const char* format, ...) {
  va_list args;
  va_start(args, format);
  const OfxStatus s = record(type, format, args);
  va_end(args);
  return s;
}

OfxStatus clear_persistent(void*) {
  return kOfxStatOK;
}

const OfxMessageSuiteV1 kV1{message};
const OfxMessageSuiteV2 kV2{message, message, clear_persistent};

}  // namespace

const OfxMessageSuiteV1* message_suite_v1() {
  return &kV1;
}
const OfxMessageSuiteV2* message_suite_v2() {
  return &kV2;
}

}  // namespace crease::test::ofx_host
