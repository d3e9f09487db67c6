// SPDX-License-Identifier: Apache-2.0
// The renderer on a face of about a million triangles at 1920 × 1080: LeePerrySmith from the
// shared data (17.7k triangles, Loop level 3: 1.13M) when present, else a generated head-like
// ellipsoid (Catmull-Clark level 2 of 128 × 256 quads: 1.05M). Prints
// - scene build time (subdivision, shading fields and BVH; the Embree BVH alone) and peak memory;
// - raw Embree closest-hit rates (bench/raw_embree.h) for camera rays one at a time, as row
//   streams and as 4 × 2 tile packets, and for incoherent random rays;
// - the renderer's primary-visibility rate (CameraRays::trace, the pass every render sample
//   starts with: camera rays and their hits) and its ratio to the fastest raw coherent rate
//   (goal ≥ 0.8); and the rate of the whole first pass with shading and the default AOVs (a
//   render with no lights), with its ratio;
// - path-tracing samples per second (skin with subsurface, a key light and a sky, depth 4);
// - preview time at 960 × 540 (goal ≤ 100 ms), and the same frames with the camera hits,
//   shading points and unchanged lights' shares kept between them (PrimaryHits) while the key
//   light moves, as the Relight node renders them (goal ≤ 25 ms);
// - each sampler's relative RMSE against its own 1024-spp render at 4, 16 and 64 spp and the
//   time each took, and the error each reaches in the time independent numbers take for 16
//   spp (Lambert albedo 0.5, one directional light, black background, 320 × 240, depth 4:
//   the set-up of the comparison with Cycles in renderer/README.md).
// Runs in about a minute on 2 cores.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <sys/resource.h>
#include <tbb/parallel_for.h>

#include "bench/raw_embree.h"
#include "io/mesh_file.h"
#include "renderer/camera_rays.h"
#include "renderer/integrator.h"
#include "renderer/render_scene.h"
#include "renderer/subdivision.h"
#include "tests/synthetic_meshes.h"

using namespace crease;
using namespace crease::renderer;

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

template <class Run>
double best_rate(Run&& run) {
  double best = 0;
  for (int i = 0; i < kRuns; ++i) best = std::max(best, run());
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
  skin.mean_free_path = Rgb::Constant(0.05f);
  scene.materials.push_back(skin);
  scene.camera = look_at(eye, target, {0, 1, 0}, 35, 1920, 1080);

  // Peak memory is read once the scene is built, before the timing copies below exist.
  auto start = std::chrono::steady_clock::now();
  const auto geometry = std::make_shared<const SceneGeometry>(scene.meshes);
  const double build_s = seconds_since(start);
  const double scene_mib = peak_memory_mib();
  start = std::chrono::steady_clock::now();
  const double subdivide_s =
      (subdivide(mesh.mesh, mesh.subdivision, mesh.name), seconds_since(start));
  start = std::chrono::steady_clock::now();
  const double bvh_s = (EmbreeScene({&geometry->mesh(0)}), seconds_since(start));
  std::printf(
      "scene: %zu triangles; SceneGeometry (subdivision, shading fields, BVH) %.2f s, peak "
      "memory %.0f MiB; of which subdivision %.2f s and the Embree BVH %.2f s (timed again "
      "alone)\n",
      geometry->triangle_count(), build_s, scene_mib, subdivide_s, bvh_s);
  const RenderScene dark(scene, geometry);  // no lights: primary visibility alone

  const int w = 1920, h = 1080;
  const Eigen::Matrix3f world_from_pixel =
      (scene.camera.R.transpose() * scene.camera.K.inverse()).cast<float>();
  const Eigen::Vector3f origin = scene.camera.centre().cast<float>();
  const bench::RawEmbree raw(geometry->mesh(0));
  // The renderer's own primary visibility: the pass render() starts every sample with, over
  // the same rows in the same pairs.
  const CameraRays camera(scene.camera, 0, true, Sampler::sobol);
  const auto primary_visibility = [&] {
    start = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<int>(0, (h + 1) / 2), [&](const auto& pairs) {
      const DenormalsFlushed flushed;
      std::vector<CameraSample> samples;
      for (int pair = pairs.begin(); pair < pairs.end(); ++pair)
        camera.trace(geometry->embree(), 0, {0, 2 * pair, w, std::min(h, 2 * pair + 2)}, samples);
    });
    return double(w) * h / seconds_since(start);
  };
  // In rounds, each method once a round, the best of each kept: the ratios then compare the
  // same minutes of a VM whose ray rate drifts by a third between runs, as a reference timed
  // once beforehand did not.
  long hits = 0;
  double single = 0, rows = 0, tiles = 0, visibility = 0;
  for (int round = 0; round < kRuns; ++round) {
    const auto rate = [&](bench::RawEmbree::Method method) {
      return raw.camera_rate(method, world_from_pixel, origin, w, h, hits);
    };
    single = std::max(single, rate(bench::RawEmbree::Method::Single));
    rows = std::max(rows, rate(bench::RawEmbree::Method::RowStreams));
    tiles = std::max(tiles, rate(bench::RawEmbree::Method::TilePackets));
    visibility = std::max(visibility, primary_visibility());
  }
  std::printf("raw Embree, camera rays one at a time (rtcIntersect1): %.2f Mrays/s (%.1f%% hit)\n",
              single / 1e6, 100.0 * double(hits) / (double(w) * h));
  std::printf("raw Embree, camera rays as row streams of 64 (rtcIntersect1M): %.2f Mrays/s\n",
              rows / 1e6);
  std::printf("raw Embree, camera rays as 4x2 tile packets (rtcIntersect8): %.2f Mrays/s\n",
              tiles / 1e6);
  const double coherent = std::max(rows, tiles);
  const double incoherent = best_rate([&] { return raw.random_rate(w * h / 2); });
  std::printf("raw Embree, incoherent random rays (inside the bounds): %.2f Mrays/s\n",
              incoherent / 1e6);
  std::printf(
      "renderer primary visibility (CameraRays::trace): %.2f Mrays/s = %.2f x the fastest raw "
      "coherent rate (goal >= 0.8), %.2f x raw one at a time\n",
      visibility / 1e6, visibility / coherent, visibility / single);

  const AovLayout layout(AovLayout::default_names(), {});
  Image image(Rect::from_size(w, h), layout.channels());
  RenderOptions preview;
  preview.preview = true;
  const double shaded = best_rate([&] {
    start = std::chrono::steady_clock::now();
    renderer::render(dark, layout, preview, image.bounds(), image);
    return double(w) * h / seconds_since(start);
  });
  std::printf(
      "renderer first pass with shading and the %d default AOV channels (no lights): %.2f "
      "Mrays/s = %.2f x the fastest raw coherent rate\n",
      layout.channels(), shaded / 1e6, shaded / coherent);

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
  renderer::render(lit, layout, path, image.bounds(), image);
  std::printf("path tracing (skin + subsurface, depth 4): %.2f M samples/s at 1920x1080\n",
              double(w) * h / seconds_since(start) / 1e6);

  scene.camera = look_at(eye, target, {0, 1, 0}, 35, 960, 540);
  const RenderScene small(scene, geometry);
  Image half(Rect::from_size(960, 540), layout.channels());
  // Twenty frames, as an artist's interactive session makes them: the best (what the code can
  // do) and the median (what a shared machine gives).
  std::vector<double> frames;
  for (int run = 0; run < 20; ++run) {
    start = std::chrono::steady_clock::now();
    renderer::render(small, layout, preview, half.bounds(), half);
    frames.push_back(seconds_since(start) * 1e3);
  }
  std::sort(frames.begin(), frames.end());
  std::printf(
      "preview 960x540 (key + sky, 20 frames): best %.1f ms, median %.1f ms (goal <= 100 ms)\n",
      frames.front(), 0.5 * (frames[9] + frames[10]));

  // The Relight node while a light is dragged: the same camera and geometry, the key moved
  // each frame; with the hits kept, only the first frame traces camera rays.
  PrimaryHits kept_hits;
  RenderOptions kept = preview;
  kept.primary_hits = &kept_hits;
  std::vector<double> relit;
  long long reused = 0;
  for (int run = 0; run < 21; ++run) {
    Scene moved = scene;
    const float a = 0.05f * float(run);
    moved.lights[0].direction = Eigen::Vector3f(0.4f + a, 0.5f, 0.8f - a).normalized();
    const RenderScene frame(moved, geometry);
    start = std::chrono::steady_clock::now();
    const RenderStats stats = renderer::render(frame, layout, kept, half.bounds(), half);
    if (run > 0) relit.push_back(seconds_since(start) * 1e3);
    reused += stats.reused;
  }
  std::sort(relit.begin(), relit.end());
  std::printf(
      "preview 960x540 with the camera hits, shading points and the sky's share kept while the "
      "key light moves (20 frames after the first): best %.1f ms, median %.1f ms (%.2f x the "
      "preview's best; goal <= 25 ms); %lld hits reused\n",
      relit.front(), 0.5 * (relit[9] + relit[10]), relit.front() / frames.front(), reused);

  // Samplers at equal time, each against its own high-sample render.
  Scene plain;
  plain.meshes = scene.meshes;
  Material lambert;
  lambert.albedo = Rgb::Constant(0.5f);
  plain.materials = {lambert};
  plain.lights = {key};
  plain.max_depth = 4;
  plain.camera = look_at(eye, target, {0, 1, 0}, 35, 320, 240);
  const RenderScene grey(plain, geometry);
  const AovLayout beauty({}, {});
  const Rect small_image = Rect::from_size(320, 240);
  // Per sampler: (seconds, relative RMSE) at 4, 16 and 64 spp.
  std::vector<std::pair<double, double>> measured[2];
  for (Sampler sampler : {Sampler::sobol, Sampler::independent}) {
    const char* name = sampler == Sampler::sobol ? "sobol" : "independent";
    RenderOptions o;
    o.sampler = sampler;
    o.samples = 1024;
    Image reference(small_image, beauty.channels());
    renderer::render(grey, beauty, o, small_image, reference);
    double sum_ref = 0;
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 320; ++x) sum_ref += reference.at(x, y, 0);
    std::printf("sampler %s, relative RMSE against its 1024-spp render:", name);
    for (int spp : {4, 16, 64}) {
      o.samples = spp;
      Image test(small_image, beauty.channels());
      start = std::chrono::steady_clock::now();
      renderer::render(grey, beauty, o, small_image, test);
      const double t = seconds_since(start);
      double sum = 0;
      for (int y = 0; y < 240; ++y)
        for (int x = 0; x < 320; ++x)
          for (int c = 0; c < 3; ++c) {
            const double d = test.at(x, y, c) - reference.at(x, y, c);
            sum += d * d;
          }
      const double rmse = std::sqrt(sum / (3.0 * 320 * 240)) / (sum_ref / (320.0 * 240));
      std::printf(" %d spp %.2f%% in %.3f s;", spp, 100 * rmse, t);
      measured[int(sampler)].emplace_back(t, rmse);
    }
    std::printf("\n");
  }
  // At equal time: each sampler's error at the time independent numbers took for 16 spp,
  // interpolated in log-log between its measured points.
  const double budget = measured[int(Sampler::independent)][1].first;
  const auto at_time = [&](const std::vector<std::pair<double, double>>& m) {
    std::size_t k = 0;
    while (k + 2 < m.size() && m[k + 1].first < budget) ++k;
    const double f = std::log(budget / m[k].first) / std::log(m[k + 1].first / m[k].first);
    return std::exp(std::log(m[k].second) + f * std::log(m[k + 1].second / m[k].second));
  };
  const double sobol_error = at_time(measured[int(Sampler::sobol)]),
               independent_error = at_time(measured[int(Sampler::independent)]);
  std::printf(
      "samplers at equal time (%.3f s, independent's 16 spp): sobol %.2f%%, independent %.2f%% "
      "(%.2f x less error)\n",
      budget, 100 * sobol_error, 100 * independent_error, independent_error / sobol_error);
  std::printf("peak memory of the whole benchmark (with its raw Embree scene): %.0f MiB\n",
              peak_memory_mib());
  return 0;
}
