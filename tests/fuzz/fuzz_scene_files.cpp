// SPDX-License-Identifier: Apache-2.0
// SCENE.json and LOOKDEV.json from the same bytes, as `crease render` and `crease lookdev` read
// them, beside files of the target's own that they may name: a quad with UVs (face.obj), a
// camera (cam.json), a 4 × 2 map (map.exr) and a valid scene (scene.json) for a look to name.
#include <vector>

#include <OpenImageIO/imageio.h>

#include "renderer/lookdev_file.h"
#include "renderer/scene_file.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

void write_aux_files() {
  using crease::fuzz::write_file;
  write_file("face.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
             "f 1/1 2/2 4/4 3/3\n");
  write_file("cam.json",
             R"({"K": [[100, 0, 32], [0, 100, 24], [0, 0, 1]], "R": [[1, 0, 0], [0, 1, 0],)"
             R"( [0, 0, 1]], "t": [0, 0, 5], "width": 64, "height": 48})");
  write_file("scene.json",
             R"({"camera": {"capture": "cam.json"}, "meshes": [{"obj": "face.obj",)"
             R"( "material": "m"}], "materials": {"m": {"type": "skin", "maps": {"albedo":)"
             R"( "map.exr"}}}, "lights": [{"type": "environment", "map": "map.exr"}]})");
  const std::string map = (crease::fuzz::folder() / "map.exr").string();
  const OIIO::ImageSpec spec(4, 2, 3, OIIO::TypeDesc::HALF);
  const std::vector<float> pixels(4 * 2 * 3, 0.5f);
  auto out = OIIO::ImageOutput::create(map);
  if (!out || !out->open(map, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()))
    std::abort();
  out->close();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace crease;
  static const bool aux = (write_aux_files(), true);
  (void)aux;
  fuzz::read_as_file(data, size, "SCENE.json",
                     [](const std::filesystem::path& p) { (void)renderer::read_scene_file(p, 7); });
  fuzz::read_as_file(data, size, "LOOKDEV.json",
                     [](const std::filesystem::path& p) { (void)renderer::read_lookdev_file(p); });
  return 0;
}
