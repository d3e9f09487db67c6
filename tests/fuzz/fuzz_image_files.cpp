// SPDX-License-Identifier: Apache-2.0
// Image files through the project's reading path (headers, the size check, pixels): the bytes
// as an EXR, a PNG and a PFM, the format chosen by the file name as the CLI's readers see it.
#include "io/image_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace crease;
  namespace fs = std::filesystem;
  for (const char* name : {"image.exr", "image.png", "image.pfm"})
    fuzz::read_as_file(data, size, name, [](const fs::path& p) {
      (void)read_headers(p);
      (void)read_image(p);
    });
  return 0;
}
