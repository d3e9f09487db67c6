// SPDX-License-Identifier: Apache-2.0
// Baking a camera-space normal map into a 2048 × 2048 UV layout and back, on the generated
// face-like patch (256 × 256 quads, 131k triangles) seen obliquely by a 1024 × 1024 camera.
// Prints the round-trip error where the surface is seen away from its outline (mean and max, in
// degrees and in vector units) and the throughput of each step. Runs in a few seconds.
//
//   bench_bake [--size N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "nodes/image/image.h"
#include "nodes/mesh/bake.h"
#include "nodes/mesh/uv_padding.h"
#include "tests/synthetic_meshes.h"

using namespace crease;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  int size = 2048;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--size") == 0) size = std::atoi(argv[i + 1]);
  const Camera camera = look_at({0.9, 0.3, 2.2}, {0, 0, 0.2}, {0, 1, 0}, 35, 1024, 1024);
  const Mesh mesh = test::grid_mesh(test::face_point, 256);

  // A smooth unit-normal field in the image: tilts of up to about 17°.
  Image map(Rect::from_size(camera.width, camera.height), 4);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector3d n =
          Eigen::Vector3d(0.3 * std::sin(x / 40.0), 0.3 * std::cos(y / 35.0), 1).normalized();
      float* p = map.pixel(x, y);
      p[0] = float(n.x()), p[1] = float(n.y()), p[2] = float(n.z()), p[3] = 1;
    }

  auto start = std::chrono::steady_clock::now();
  const BakeScene scene(mesh, camera, size, "face");
  const double prepare = seconds_since(start);
  const Rect layout = Rect::from_size(size, size);
  Image uv(layout, 4), padded(layout, 4), back(map.bounds(), 4);
  start = std::chrono::steady_clock::now();
  bake_to_uv(uv, map, scene, layout);
  const double to_uv = seconds_since(start);
  start = std::chrono::steady_clock::now();
  pad_uv_islands(padded, uv, layout, {4});
  const double pad = seconds_since(start);
  start = std::chrono::steady_clock::now();
  bake_to_camera(back, padded, scene, back.bounds());
  const double to_camera = seconds_since(start);

  double sum_deg = 0, max_deg = 0, sum_vec = 0, max_vec = 0;
  long compared = 0, seen = 0;
  for (int y = 2; y < camera.height - 2; ++y)
    for (int x = 2; x < camera.width - 2; ++x) {
      seen += back.at(x, y, 3) > 0;
      if (!test::full_weight_around(back, x, y, 2)) continue;
      const Eigen::Vector3d a(back.at(x, y, 0), back.at(x, y, 1), back.at(x, y, 2));
      const Eigen::Vector3d b(map.at(x, y, 0), map.at(x, y, 1), map.at(x, y, 2));
      const double deg = std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / std::numbers::pi;
      const double vec = (a - b).norm();
      sum_deg += deg, max_deg = std::max(max_deg, deg);
      sum_vec += vec, max_vec = std::max(max_vec, vec);
      ++compared;
    }

  const double texels = double(size) * size, pixels = double(camera.width) * camera.height;
  std::printf("bake round trip: %d x %d layout, %zu triangles, %d x %d camera\n", size, size,
              scene.shading().triangles().size(), camera.width, camera.height);
  std::printf("  compared %ld pixels (of %ld seen) away from the outline\n", compared, seen);
  std::printf("  error: mean %.4f deg, max %.4f deg; mean %.2e, max %.2e vector units\n",
              sum_deg / compared, max_deg, sum_vec / compared, max_vec);
  std::printf("  %-28s %8.3f s\n", "prepare (shading, depth)", prepare);
  std::printf("  %-28s %8.3f s  %7.1f Mtexels/s\n", "bake to UV", to_uv, texels / to_uv / 1e6);
  std::printf("  %-28s %8.3f s  %7.1f Mtexels/s\n", "pad 4 texels", pad, texels / pad / 1e6);
  std::printf("  %-28s %8.3f s  %7.1f Mpixels/s\n", "bake to camera", to_camera,
              pixels / to_camera / 1e6);
  return 0;
}
