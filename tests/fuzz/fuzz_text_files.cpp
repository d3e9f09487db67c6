// SPDX-License-Identifier: Apache-2.0
// The line formats: markers CSV, lights files (directions and intensities), OBJ meshes.
#include "io/light_file.h"
#include "io/marker_file.h"
#include "io/mesh_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace crease;
  namespace fs = std::filesystem;
  fuzz::read_as_file(data, size, "markers.csv", [](const fs::path& p) { read_marker_file(p); });
  fuzz::read_as_file(data, size, "lights.txt", [](const fs::path& p) {
    std::vector<PhotometricLight> lights = read_light_file(p);
    read_light_intensities(p, lights);
  });
  fuzz::read_as_file(data, size, "mesh.obj", [](const fs::path& p) { read_mesh_file(p); });
  return 0;
}
