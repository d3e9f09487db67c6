// SPDX-License-Identifier: Apache-2.0
// Photometric stereo on a DiLiGenT-sized stack: 96 RGB photos of 612×512, rendered here from a
// known surface (every pixel solvable), so the rate measures the per-pixel fit alone.
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "nodes/image/image.h"
#include "nodes/normals/photometric_stereo.h"

namespace {

using namespace crease;

constexpr int kWidth = 612, kHeight = 512, kLights = 96;

struct Stack {
  std::vector<Image> photos;
  std::vector<ConstImageView> views;
  std::vector<PhotometricLight> lights;
};

/// A shallow dome over the whole frame (tilts up to ~35°) with a grey-green albedo, lit by 96
/// lights on a Fibonacci spiral within 50° of the view, with Blinn-Phong highlights so the
/// robust fit has outliers to reject.
const Stack& stack() {
  static const Stack s = [] {
    Stack st;
    const double cap = 1 - std::cos(50 * std::numbers::pi / 180);
    for (int i = 0; i < kLights; ++i) {
      double z = 1 - cap * (i + 0.5) / kLights, r = std::sqrt(1 - z * z), phi = 2.39996 * i;
      PhotometricLight l;
      l.direction = Eigen::Vector3f(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
      l.intensity = Eigen::Vector3f(1.0f, 1.1f, 1.3f);
      st.lights.push_back(l);
    }
    const Rect frame = Rect::from_size(kWidth, kHeight);
    const double radius = 1.8 * kWidth;
    for (const PhotometricLight& l : st.lights) {
      Image im(frame, 3);
      Eigen::Vector3d ld = l.direction.cast<double>();
      Eigen::Vector3d h = (ld + Eigen::Vector3d(0, 0, 1)).normalized();
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
          Eigen::Vector3d n((x - kWidth / 2.0) / radius, (kHeight / 2.0 - y) / radius, 0);
          n.z() = std::sqrt(1 - n.squaredNorm());
          double shade = std::max(0.0, n.dot(ld));
          double spec = shade > 0 ? 0.5 * std::pow(std::max(0.0, n.dot(h)), 80) : 0.0;
          const double albedo[3] = {0.55, 0.6, 0.4};
          for (int c = 0; c < 3; ++c)
            im.at(x, y, c) = float(l.intensity[c] * (albedo[c] * shade + spec));
        }
      st.photos.push_back(std::move(im));
    }
    st.views.assign(st.photos.begin(), st.photos.end());
    return st;
  }();
  return s;
}

void run(benchmark::State& state, const PhotometricStereoOptions& options) {
  const Stack& s = stack();
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              std::size_t(state.range(0)));
  const Rect frame = Rect::from_size(kWidth, kHeight);
  Image normals(frame, 4), albedo(frame, 3);
  auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    photometric_stereo(normals, albedo, s.views, s.lights, {}, frame, options);
    benchmark::DoNotOptimize(normals.data());
  }
  // Wall-clock rate, as a user waiting for the result sees it.
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  state.counters["Mpix/s"] = double(frame.area()) * double(state.iterations()) * 1e-6 / seconds;
}

void BM_PhotometricStereoRobust(benchmark::State& state) {
  run(state, {});
}
void BM_PhotometricStereoLeastSquares(benchmark::State& state) {
  run(state, PhotometricStereoOptions::least_squares());
}

}  // namespace

BENCHMARK(BM_PhotometricStereoRobust)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PhotometricStereoLeastSquares)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_MAIN();
