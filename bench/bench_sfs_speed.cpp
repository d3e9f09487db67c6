// SPDX-License-Identifier: Apache-2.0
// The shape-from-shading formula (nodes/normals/shape_from_shading.h) on a 4096x4096 photo: Mpix/s
// and the ratio to the memcpy roofline for the bytes it must move, which are its input luminance (4
// B per pixel) and its RGBA float normals (16 B per pixel); see bench/roofline.h for the traffic
// convention. Temporaries the implementation makes are not counted: they are its cost. The label
// names the row kernel this CPU runs (nodes/normals/shape_from_shading_formula.h).
// BM_formula_traffic is the same bytes moved with no arithmetic, in the same row bands and plain
// stores: what this machine allows a kernel that stores as the formula does, beside memcpy's
// non-temporal copy.
#include <cmath>
#include <cstdint>

#include <benchmark/benchmark.h>

#include "bench/roofline.h"
#include "nodes/image/image.h"
#include "nodes/image/parallel.h"
#include "nodes/normals/shape_from_shading.h"
#include "nodes/normals/shape_from_shading_formula.h"

namespace {

using crease::Image;
using crease::Rect;

// A field of bumps lit from the upper right: every pixel shaded, none in shadow.
Image photo(const Rect& r) {
  Image image(r, 1);
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      image.at(x, y, 0) = 0.55f + 0.4f * std::sin(0.031f * float(x)) * std::cos(0.027f * float(y));
  return image;
}

void BM_shape_from_shading(benchmark::State& state) {
  const int size = int(state.range(0));
  const Rect r = Rect::from_size(size, size);
  Image intensity = photo(r), normals(r, 4);
  crease::ShapeFromShadingOptions options;
  options.light = Eigen::Vector3f(0.3f, 0.3f, 0.9f).normalized();
  options.imin = 0.0f;
  options.imax = 1.0f;
  options.gradient.sigma = float(state.range(1)) / 10.0f;
  crease::shape_from_shading(normals, intensity, {}, r, options);  // warm-up, untimed
  crease::bench::PairedRoofline paired(r.area() * std::int64_t(sizeof(float)) * (1 + 4));
  for (auto _ : state) {
    paired.iteration(state, [&] {
      crease::shape_from_shading(normals, intensity, {}, r, options);
      benchmark::DoNotOptimize(normals.data());
    });
  }
  state.counters["pixels"] =
      benchmark::Counter(double(r.area()), benchmark::Counter::kIsIterationInvariantRate);
  paired.set_counters(state);
  state.SetLabel(crease::sfs_fastest_isa() == crease::SfsIsa::avx512 ? "AVX-512 kernel"
                                                                     : "AVX2 kernel");
}

// Each pixel's luminance read and written to all four channels of its RGBA pixel.
void BM_formula_traffic(benchmark::State& state) {
  const Rect r = Rect::from_size(int(state.range(0)), int(state.range(0)));
  Image intensity = photo(r), normals(r, 4);
  const auto copy = [&] {
    crease::parallel_rows(
        r,
        [&](int y0, int y1) {
          for (int y = y0; y < y1; ++y) {
            const float* in = &intensity.at(r.x0, y, 0);
            float* out = &normals.at(r.x0, y, 0);
            for (int x = 0; x < r.width(); ++x)
              for (int c = 0; c < 4; ++c) out[4 * x + c] = in[x];
          }
        },
        64);
  };
  copy();  // warm-up, untimed
  crease::bench::PairedRoofline paired(r.area() * std::int64_t(sizeof(float)) * (1 + 4));
  for (auto _ : state) {
    paired.iteration(state, [&] {
      copy();
      benchmark::DoNotOptimize(normals.data());
    });
  }
  state.counters["pixels"] =
      benchmark::Counter(double(r.area()), benchmark::Counter::kIsIterationInvariantRate);
  paired.set_counters(state);
}
BENCHMARK(BM_formula_traffic)->Arg(4096)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arguments: image size, gradient sigma in tenths of a pixel (0: central differences).
BENCHMARK(BM_shape_from_shading)
    ->Args({4096, 0})
    ->Args({4096, 10})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
