// SPDX-License-Identifier: Apache-2.0
// The renderer on a face of about a million triangles at 1920 × 1080: LeePerrySmith from the
// shared data (17.7k triangles, Loop level 3: 1.13M) when present, else a generated head-like
// ellipsoid (Catmull-Clark level 2 of 128 × 256 quads: 1.05M). Prints
// - scene build time (subdivision, shading fields and BVH; the Embree BVH alone) and peak memory;
// - raw Embree closest-hit rates for coherent primary rays and for incoherent random rays;
// - the renderer's primary-visibility rate (camera rays, shading, AOVs, no lights) and its ratio
//   to the raw coherent rate (goal ≥ 0.8);
// - path-tracing samples per second (skin with subsurface, a key light and a sky, depth 4);
// - preview time at 960 × 540 (goal ≤ 100 ms).
// Runs in well under a minute on 2 cores.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include <sys/resource.h>
#include <tbb/parallel_for.h>

#include "io/mesh_file.h"
#include "renderer/integrator.h"
#include "renderer/render_scene.h"
#include "renderer/sampling.h"
#include "renderer/subdivision.h"
#include "tests/synthetic_meshes.h"

using namespace crease;
using namespace crease::render;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double peak_memory_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

constexpr int kRuns = 3;  // rates are the best of three runs: the machine is shared

/// Casts `count` rays made by `make(i)` through the raw Embree scene in parallel, in blocks of
/// 1920 (a camera row); rays per second. `coherent`: each block in one intersect_coherent() call
/// (Embree's coherent stream, as the renderer traces camera rays), else one rtcIntersect1 each.
template <class Make>
double raw_rate(const EmbreeScene& embree, int count, bool coherent, Make&& make) {
  constexpr int kBlock = 1920;
  double best = 0;
  for (int run = 0; run < kRuns; ++run) {
    std::atomic<long> hits = 0;
    const auto start = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<int>(0, (count + kBlock - 1) / kBlock, 1),
                      [&](const tbb::blocked_range<int>& r) {
                        const DenormalsFlushed flushed;
                        std::vector<Ray> rays;
                        std::vector<std::optional<Hit>> found(kBlock);
                        long local = 0;
                        for (int block = r.begin(); block < r.end(); ++block) {
                          rays.clear();
                          for (int i = block * kBlock; i < std::min(count, (block + 1) * kBlock);
                               ++i)
                            rays.push_back(make(i));
                          const int n = int(rays.size());
                          if (coherent)
                            embree.intersect_coherent(rays.data(), found.data(), n);
                          else
                            for (int i = 0; i < n; ++i)
                              found[std::size_t(i)] = embree.intersect(rays[std::size_t(i)]);
                          for (int i = 0; i < n; ++i) local += found[std::size_t(i)].has_value();
                        }
                        hits += local;
                      });
    best = std::max(best, count / seconds_since(start));
    if (run == 0) std::printf("    (%.1f%% of the rays hit)\n", 100.0 * double(hits) / count);
  }
  return best;
}

}  // namespace

int main() {
  const std::filesystem::path lee = std::filesystem::path(CREASE_SOURCE_DIR) /
                                    "../shared/data/meshes/LeePerrySmith/LeePerrySmith.obj";
  Scene scene;
  SceneMesh mesh;
  Eigen::Vector3d eye, target(0, 0, 0);
  if (std::filesystem::exists(lee)) {
    mesh.name = lee.string();
    mesh.mesh = read_mesh_file(lee);
    mesh.subdivision = {SubdivScheme::Loop, 3, {}};
    eye = {0, 0.5, 14};
    std::printf("mesh: %s (%d triangles), Loop level 3\n", lee.c_str(), mesh.mesh.face_count());
  } else {
    std::printf("mesh: %s absent; a generated head-like ellipsoid instead\n", lee.c_str());
    mesh.name = "generated head";
    mesh.mesh = test::uv_sphere(1, 128, 256);
    for (Eigen::Vector3d& p : mesh.mesh.positions) p = p.cwiseProduct(Eigen::Vector3d(3.2, 4, 3.6));
    mesh.subdivision = {SubdivScheme::Catmark, 2, {}};
    eye = {0, 0.5, 16};
  }
  scene.meshes.push_back(mesh);
  Material skin;
  skin.type = MaterialType::Skin;
  skin.albedo = {0.75f, 0.5f, 0.4f};
  skin.mean_free_path = 0.05f;
  scene.materials.push_back(skin);
  scene.camera = look_at(eye, target, {0, 1, 0}, 35, 1920, 1080);

  auto start = std::chrono::steady_clock::now();
  const Mesh refined = subdivide(mesh.mesh, mesh.subdivision, mesh.name);
  const double subdivide_s = seconds_since(start);
  start = std::chrono::steady_clock::now();
  const auto geometry = std::make_shared<const SceneGeometry>(scene.meshes);
  const double build_s = seconds_since(start);
  start = std::chrono::steady_clock::now();
  const EmbreeScene bvh({&geometry->mesh(0)});
  const double bvh_s = seconds_since(start);
  std::printf(
      "scene: %zu triangles; subdivision %.2f s; SceneGeometry (subdivision, shading "
      "fields, BVH) %.2f s; Embree BVH alone %.2f s; peak memory %.0f MiB\n",
      geometry->triangle_count(), subdivide_s, build_s, bvh_s, peak_memory_mib());
  const RenderScene dark(scene, geometry);  // no lights: primary visibility alone

  const int w = 1920, h = 1080;
  const Eigen::Matrix3f world_from_pixel =
      (scene.camera.R.transpose() * scene.camera.K.inverse()).cast<float>();
  const Eigen::Vector3f origin = scene.camera.centre().cast<float>();
  const auto camera_ray = [&](int i) {
    const Eigen::Vector3f d =
        world_from_pixel * Eigen::Vector3f(float(i % w) + 0.5f, float(i / w) + 0.5f, 1);
    return Ray{origin, d.normalized(), 0, std::numeric_limits<float>::infinity()};
  };
  const double single = raw_rate(bvh, w * h, false, camera_ray);
  std::printf("raw Embree, primary rays one at a time (rtcIntersect1): %.2f Mrays/s\n",
              single / 1e6);
  const double coherent = raw_rate(bvh, w * h, true, camera_ray);
  std::printf("raw Embree, primary rays as coherent streams (rtcIntersect1M): %.2f Mrays/s\n",
              coherent / 1e6);
  const Eigen::AlignedBox3f box = bvh.bounds();
  const double incoherent = raw_rate(bvh, w * h / 2, false, [&](int i) {
    SampleStream random(0, i, 0, 0);
    const Eigen::Vector2f a = random.next2(), b = random.next2();
    const Eigen::Vector3f o =
        box.min() + box.sizes().cwiseProduct(Eigen::Vector3f(a.x(), a.y(), b.x()));
    return Ray{o, uniform_sphere(random.next2()), 0, std::numeric_limits<float>::infinity()};
  });
  std::printf("raw Embree, incoherent random rays (inside the bounds): %.2f Mrays/s\n",
              incoherent / 1e6);

  const AovLayout layout(AovLayout::default_names(), {});
  Image image(Rect::from_size(w, h), layout.channels());
  RenderOptions preview;
  preview.preview = true;
  double primary = 0;
  for (int run = 0; run < kRuns; ++run) {
    start = std::chrono::steady_clock::now();
    render::render(dark, layout, preview, image.bounds(), image);
    primary = std::max(primary, double(w) * h / seconds_since(start));
  }
  std::printf(
      "renderer primary visibility (shading + AOVs): %.2f Mrays/s = %.2f x raw coherent "
      "streams (goal >= 0.8), %.2f x raw one at a time\n",
      primary / 1e6, primary / coherent, primary / single);

  Light key;
  key.type = LightType::Directional;
  key.direction = Eigen::Vector3f(0.4f, 0.5f, 0.8f).normalized();
  key.irradiance = Rgb::Constant(3);
  Light sky;
  sky.type = LightType::Environment;
  sky.radiance = {0.3f, 0.35f, 0.4f};
  scene.lights = {key, sky};
  const RenderScene lit(scene, geometry);
  RenderOptions path;
  path.samples = 1;
  path.max_depth = 4;
  start = std::chrono::steady_clock::now();
  render::render(lit, layout, path, image.bounds(), image);
  std::printf("path tracing (skin + subsurface, depth 4): %.2f M samples/s at 1920x1080\n",
              double(w) * h / seconds_since(start) / 1e6);

  scene.camera = look_at(eye, target, {0, 1, 0}, 35, 960, 540);
  const RenderScene small(scene, geometry);
  Image half(Rect::from_size(960, 540), layout.channels());
  double best = 1e9;
  for (int run = 0; run < 5; ++run) {
    start = std::chrono::steady_clock::now();
    render::render(small, layout, preview, half.bounds(), half);
    best = std::min(best, seconds_since(start));
  }
  std::printf("preview 960x540 (key + sky, best of 5): %.1f ms (goal <= 100 ms)\n", best * 1e3);
  std::printf("peak memory: %.0f MiB\n", peak_memory_mib());
  return 0;
}
