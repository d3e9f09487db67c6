// SPDX-License-Identifier: Apache-2.0
// Reading and writing a 2048x2048 half RGBA EXR: Crease's io (read_image + write_image, in this
// process), the `crease convert` program, and `oiiotool in.exr -o out.exr`, in the same run.
//
// Counter speedup_vs_oiiotool = (oiiotool's time) / (this benchmark's time): above 1 is faster
// than oiiotool. The programs' times include starting the process (each loads OpenImageIO's
// ~260 shared libraries); the *_startup benchmarks measure that part alone.
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <unistd.h>

#include "io/atomic_output.h"
#include "io/image_file.h"

namespace {
namespace fs = std::filesystem;

constexpr int kSize = 2048;

// A folder holding in.exr for the whole run, removed at exit.
struct Workspace {
  fs::path dir;
  fs::path input;
  Workspace() {
    dir = fs::temp_directory_path() / ("crease-bench-convert-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    input = dir / "in.exr";
    const crease::Rect r = crease::Rect::from_size(kSize, kSize);
    crease::Image pixels(r, 4);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        float* p = pixels.pixel(x, y);
        p[0] = float(x) / kSize;
        p[1] = float(y) / kSize;
        p[2] = float((x * 31 + y * 17) % 997) / 997.0f;  // some detail for the compressor
        p[3] = 1.0f;
      }
    crease::ImageHeader header;
    header.display_window = r;
    header.channel_names = {"R", "G", "B", "A"};
    crease::AtomicOutput out(input, {});
    crease::WriteOptions options;
    options.type = crease::PixelType::Half;
    crease::write_image(out, pixels, header, options);
  }
  ~Workspace() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const Workspace& workspace() {
  static Workspace w;
  return w;
}

// Built with += rather than "'" + string: GCC 12 gives a false -Wrestrict on the latter.
std::string quoted(const fs::path& p) {
  std::string q = "'";
  q += p.string();
  q += '\'';
  return q;
}

bool run(const std::string& command) {
  return std::system(command.c_str()) == 0;
}

std::string oiiotool_command() {
  const Workspace& w = workspace();
  return "oiiotool " + quoted(w.input) + " -o " + quoted(w.dir / "out_oiiotool.exr");
}

// oiiotool's time for the conversion, best of three, measured once: the ratio's denominator.
double oiiotool_seconds() {
  static double best = [] {
    double b = 0;
    for (int i = 0; i < 3; ++i) {
      auto start = std::chrono::steady_clock::now();
      if (!run(oiiotool_command())) return 0.0;
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (i == 0 || s < b) b = s;
    }
    return b;
  }();
  return best;
}

void set_ratio(benchmark::State& state) {
  if (double s = oiiotool_seconds(); s > 0)
    state.counters["speedup_vs_oiiotool"] =
        benchmark::Counter(s, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_io_read_write(benchmark::State& state) {
  const Workspace& w = workspace();
  const fs::path output = w.dir / "out_io.exr";
  for (auto _ : state) {
    crease::ImageFile file = crease::read_image(w.input);
    crease::AtomicOutput out(output, {w.input});
    crease::WriteOptions options;
    options.type = crease::PixelType::Half;
    crease::write_image(out, file.pixels, file.header, options);
  }
  set_ratio(state);
}

void run_command_benchmark(benchmark::State& state, const std::string& command) {
  for (auto _ : state)
    if (!run(command)) {
      state.SkipWithError(("failed: " + command).c_str());
      break;
    }
  set_ratio(state);
}

void BM_crease_convert(benchmark::State& state) {
  const Workspace& w = workspace();
  run_command_benchmark(state, quoted(CREASE_EXE) + " -q convert " + quoted(w.input) + " -o " +
                                   quoted(w.dir / "out_crease.exr"));
}

void BM_oiiotool(benchmark::State& state) {
  run_command_benchmark(state, oiiotool_command());
}

void BM_crease_startup(benchmark::State& state) {
  run_command_benchmark(state, quoted(CREASE_EXE) + " --version > /dev/null");
}

void BM_oiiotool_startup(benchmark::State& state) {
  run_command_benchmark(state, "oiiotool --version > /dev/null");
}

BENCHMARK(BM_io_read_write)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_crease_convert)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_oiiotool)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_crease_startup)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_oiiotool_startup)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
