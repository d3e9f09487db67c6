// SPDX-License-Identifier: Apache-2.0
// Frame sets and frame tokens: the bytes as a frame set and as a path to expand.
#include <string_view>

#include "io/frame_set.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace crease;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)parse_frame_set(text);
  } catch (const Error&) {
  }
  try {
    if (has_frame_token(text)) (void)expand_frame_path(text, -1001);
  } catch (const Error&) {
  }
  return 0;
}
