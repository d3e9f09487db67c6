// SPDX-License-Identifier: Apache-2.0
// copy_channels (nodes/image/copy_channels.h) on a 4096x4096 RGBA float image, against memcpy of
// the same bytes in the same run. Counters: pixels (per second: Mpix/s shows as "M/s"),
// bytes_per_second and roofline (see bench/roofline.h for the traffic convention).
#include <cstdint>
#include <cstring>

#include <benchmark/benchmark.h>

#include "bench/roofline.h"
#include "nodes/image/copy_channels.h"
#include "nodes/image/image.h"

namespace {

using crease::Image;
using crease::Rect;

Image pattern(Rect bounds, int channels) {
  Image image(bounds, channels);  // the constructor's fill touches every page
  float* p = image.data();
  std::size_t n = std::size_t(bounds.area()) * std::size_t(channels);
  for (std::size_t i = 0; i < n; ++i) p[i] = float(i % 1021) * (1.0f / 1021.0f);
  return image;
}

void set_pixel_counter(benchmark::State& state, const Rect& r) {
  state.counters["pixels"] =
      benchmark::Counter(double(r.area()), benchmark::Counter::kIsIterationInvariantRate);
}

// dst = src, every channel: reads 16 B and writes 16 B per pixel.
void BM_copy_channels_identity(benchmark::State& state) {
  const int size = int(state.range(0));
  const Rect r = Rect::from_size(size, size);
  Image src = pattern(r, 4), dst(r, 4);
  crease::copy_channels(dst, src, r);  // warm-up, untimed
  for (auto _ : state) {
    crease::copy_channels(dst, src, r);
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  set_pixel_counter(state, r);
  crease::bench::set_traffic_counters(state, r.area() * 4 * std::int64_t(sizeof(float)) * 2);
}

// RGBA -> RGB: reads 16 B per pixel (A shares R, G, B's cache lines, so all of the source is
// read) and writes 12 B.
void BM_copy_channels_rgba_to_rgb(benchmark::State& state) {
  const int size = int(state.range(0));
  const Rect r = Rect::from_size(size, size);
  Image src = pattern(r, 4), dst(r, 3);
  crease::CopyChannelsOptions pick;
  pick.source_channel = {0, 1, 2};
  crease::copy_channels(dst, src, r, pick);  // warm-up, untimed
  for (auto _ : state) {
    crease::copy_channels(dst, src, r, pick);
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  set_pixel_counter(state, r);
  crease::bench::set_traffic_counters(state, r.area() * (4 + 3) * std::int64_t(sizeof(float)));
}

// The reference: memcpy of the identity copy's bytes, with the roofline's threads.
void BM_memcpy_rgba(benchmark::State& state) {
  const int size = int(state.range(0));
  const Rect r = Rect::from_size(size, size);
  Image src = pattern(r, 4), dst(r, 4);
  const std::size_t bytes = std::size_t(r.area()) * 4 * sizeof(float);
  const int threads = crease::bench::default_threads();
  crease::bench::parallel_memcpy(dst.data(), src.data(), bytes, threads);  // warm-up, untimed
  for (auto _ : state) {
    crease::bench::parallel_memcpy(dst.data(), src.data(), bytes, threads);
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  set_pixel_counter(state, r);
  crease::bench::set_traffic_counters(state, std::int64_t(bytes) * 2);
}

// Real time: copy_channels runs on TBB's threads, the main thread's CPU time would not count them.
BENCHMARK(BM_memcpy_rgba)->Arg(4096)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_copy_channels_identity)->Arg(4096)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_copy_channels_rgba_to_rgb)->Arg(4096)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
