// SPDX-License-Identifier: Apache-2.0
// Detail maps at 4096×4096 RGBA float (256 MiB per map): blend_detail of 8 maps against the
// memcpy roofline (goal: ≥ 0.6), the regional blend, and normal_difference and
// apply_detail throughput. Counters: pixels (per second, "M/s" = Mpix/s), bytes_per_second and
// roofline (bench/roofline.h: bytes read + written, each once). Images of this size are on huge
// pages (nodes/image/image.h), as the roofline's buffers are.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/roofline.h"
#include "nodes/detail/apply_detail.h"
#include "nodes/detail/blend_detail.h"
#include "nodes/detail/normal_difference.h"
#include "nodes/image/image.h"

namespace {

using namespace crease;

constexpr int kSize = 4096;
constexpr int kMaps = 8;
constexpr std::int64_t kMapBytes = std::int64_t(kSize) * kSize * 4 * sizeof(float);
constexpr std::int64_t kMaskBytes = std::int64_t(kSize) * kSize * sizeof(float);
const Rect kFrame = Rect::from_size(kSize, kSize);

/// A map whose pixels are unit-ish vectors that vary per pixel and per `seed`, A = 1: values a
/// compiler cannot fold.
Image vectors(int seed) {
  Image image(kFrame, 4);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      float* p = image.view().pixel(x, y);
      const float u = float((x * 31 + y * 17 + seed * 101) % 1024) / 2048.0f - 0.25f;
      const float v = float((x * 13 + y * 29 + seed * 37) % 1024) / 2048.0f - 0.25f;
      p[0] = u, p[1] = v, p[2] = std::sqrt(1 - u * u - v * v), p[3] = 1;
    }
  return image;
}

/// The eight difference maps, made once for every benchmark (2 GiB; first touch takes seconds).
const std::vector<Image>& details() {
  static const std::vector<Image> maps = [] {
    std::vector<Image> m;
    for (int i = 0; i < kMaps; ++i) m.push_back(vectors(i));
    return m;
  }();
  return maps;
}

void set_pixel_counter(benchmark::State& state) {
  state.counters["pixels"] =
      benchmark::Counter(double(kFrame.area()), benchmark::Counter::kIsIterationInvariantRate);
}

// The reference in the same run: memcpy moving the 8-map blend's traffic (1.125 GiB copied, so
// 2.25 GiB read + written) with every core, timed like the blend (mean over iterations, wall
// clock), so that on a shared machine both see the same contention: the blend's time over this
// one's is a ratio to the roofline that the load on the machine cancels from. (The `roofline`
// counter divides by the best of ten memcpy runs instead, which a busy machine flatters.)
void BM_memcpy_blend_traffic(benchmark::State& state) {
  const std::size_t bytes = std::size_t((kMaps + 1) * kMapBytes / 2);
  const Rect as_pixels = Rect::from_size(int(bytes / (4 * sizeof(float)) / kSize), kSize);
  Image src(as_pixels, 4), dst(as_pixels, 4);
  const int threads = crease::bench::default_threads();
  crease::bench::parallel_memcpy(dst.data(), src.data(), bytes, threads);  // warm-up, untimed
  for (auto _ : state) {
    crease::bench::parallel_memcpy(dst.data(), src.data(), bytes, threads);
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  crease::bench::set_traffic_counters(state, std::int64_t(bytes) * 2);
}

// Σ c_i D_i over 8 maps: reads 8 × 16 B and writes 16 B per pixel (2.25 GiB per iteration).
void BM_blend_8_maps(benchmark::State& state) {
  std::vector<ConstImageView> views(details().begin(), details().end());
  Image out(kFrame, 4);
  BlendDetailOptions options;
  for (int i = 0; i < kMaps; ++i) options.weights.push_back(0.125f);
  blend_detail(out, views, kFrame, options);  // warm-up, untimed
  for (auto _ : state) {
    blend_detail(out, views, kFrame, options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  set_pixel_counter(state);
  crease::bench::set_traffic_counters(state, (kMaps + 1) * kMapBytes);
}

// Three soft regions over the same 8 maps: + 3 one-channel masks read (4 B each per pixel).
void BM_blend_8_maps_3_regions(benchmark::State& state) {
  std::vector<ConstImageView> views(details().begin(), details().end());
  std::vector<Image> masks;
  for (int r = 0; r < 3; ++r) masks.emplace_back(kFrame, 1);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const float a = float(x) / kSize * 0.5f, b = float(y) / kSize * 0.5f;
      masks[0].view().pixel(x, y)[0] = a, masks[1].view().pixel(x, y)[0] = b;
      masks[2].view().pixel(x, y)[0] = 1 - a - b;
    }
  std::vector<ConstImageView> mask_views(masks.begin(), masks.end());
  RegionalBlendOptions options;
  for (int r = 0; r < 3; ++r) {
    std::vector<float> w(kMaps, 0.0f);
    for (int i = 0; i < kMaps; ++i) w[std::size_t(i)] = float((i + r) % 3) / 8.0f;
    options.weights.push_back(w);
  }
  Image out(kFrame, 4);
  blend_detail_regions(out, views, mask_views, kFrame, options);  // warm-up, untimed
  for (auto _ : state) {
    blend_detail_regions(out, views, mask_views, kFrame, options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  set_pixel_counter(state);
  crease::bench::set_traffic_counters(state, (kMaps + 1) * kMapBytes + 3 * kMaskBytes);
}

// D = E − N: reads 2 × 16 B, writes 16 B per pixel. range(0) is the high-pass radius (0: none).
void BM_normal_difference(benchmark::State& state) {
  const ConstImageView e = details()[0], n = details()[1];
  Image out(kFrame, 4);
  const NormalDifferenceOptions options{int(state.range(0))};
  normal_difference(out, e, n, {}, kFrame, options);  // warm-up, untimed
  for (auto _ : state) {
    normal_difference(out, e, n, {}, kFrame, options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  set_pixel_counter(state);
  crease::bench::set_traffic_counters(state, 3 * kMapBytes);
}

// N = add or rnm of D onto a base: reads 2 × 16 B, writes 16 B per pixel.
void BM_apply_detail(benchmark::State& state) {
  const ConstImageView base = details()[2], d = details()[3];
  Image out(kFrame, 4);
  ApplyDetailOptions options;
  options.mode = state.range(0) == 0 ? DetailMode::Add : DetailMode::Rnm;
  options.strength = 0.8f;
  apply_detail(out, base, d, {}, kFrame, options);  // warm-up, untimed
  for (auto _ : state) {
    apply_detail(out, base, d, {}, kFrame, options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  set_pixel_counter(state);
  state.SetLabel(state.range(0) == 0 ? "add" : "rnm");
  crease::bench::set_traffic_counters(state, 3 * kMapBytes);
}

// Real time: the nodes run on TBB's threads, which the main thread's CPU time would not count.
BENCHMARK(BM_memcpy_blend_traffic)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_blend_8_maps)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_blend_8_maps_3_regions)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_normal_difference)->Arg(0)->Arg(16)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_apply_detail)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
