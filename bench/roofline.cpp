// SPDX-License-Identifier: Apache-2.0
#include "bench/roofline.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <thread>
#include <tuple>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

namespace crease::bench {
namespace {

constexpr std::size_t kPage = 4096;
constexpr std::size_t kHugePage = std::size_t(2) << 20;
// Buffers are capped so a VM reporting a huge cache cannot make the measurement swap.
constexpr std::size_t kMaxBuffer = std::size_t(2) << 30;

struct FreeDeleter {
  void operator()(std::byte* p) const { std::free(p); }
};
using Buffer = std::unique_ptr<std::byte[], FreeDeleter>;

Buffer allocate(std::size_t bytes) {
  auto* p = static_cast<std::byte*>(std::aligned_alloc(kPage, bytes));
  if (!p) throw std::bad_alloc();
  return Buffer(p);
}

std::size_t round_up(std::size_t n, std::size_t multiple) {
  return (n + multiple - 1) / multiple * multiple;
}

}  // namespace

std::size_t last_level_cache_bytes() {
  for (int name : {_SC_LEVEL4_CACHE_SIZE, _SC_LEVEL3_CACHE_SIZE, _SC_LEVEL2_CACHE_SIZE})
    if (long size = ::sysconf(name); size > 0) return std::size_t(size);
  return std::size_t(32) << 20;
}

int default_threads() {
  return std::max(1, int(std::thread::hardware_concurrency()));
}

void parallel_memcpy(void* dst, const void* src, std::size_t n, int threads) {
  auto* d = static_cast<std::byte*>(dst);
  const auto* s = static_cast<const std::byte*>(src);
  if (threads <= 1 || n < kPage * std::size_t(threads)) {
    std::memcpy(d, s, n);
    return;
  }
  // Page-aligned pieces, the last taking the remainder.
  std::size_t piece = round_up(n / std::size_t(threads), kPage);
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) {
    std::size_t begin = std::min(n, piece * std::size_t(t));
    std::size_t end = t + 1 == threads ? n : std::min(n, begin + piece);
    if (begin < end) workers.emplace_back([=] { std::memcpy(d + begin, s + begin, end - begin); });
  }
  std::memcpy(d, s, std::min(n, piece));
  for (std::thread& w : workers) w.join();
}

namespace {

// The reference's source and destination, kept for the process: first-touching gigabytes costs
// seconds on a VM, and every measurement can share them.
struct Pool {
  Buffer src, dst;
  std::size_t bytes = 0;

  void reserve(std::size_t wanted) {
    if (wanted <= bytes) return;
    src.reset();
    dst.reset();
    bytes = 0;
    src = allocate(wanted);
    dst = allocate(wanted);
    // Huge pages where the kernel allows them (fewer faults and TLB misses: the best case, as a
    // roofline should be). Then touch every page, and copy once, before anything is timed.
    ::madvise(src.get(), wanted, MADV_HUGEPAGE);
    ::madvise(dst.get(), wanted, MADV_HUGEPAGE);
    std::memset(src.get(), 0x5a, wanted);
    std::memset(dst.get(), 0, wanted);
    parallel_memcpy(dst.get(), src.get(), wanted, default_threads());
    bytes = wanted;
  }
};

// One reference copy of `copy_bytes` with `threads` threads from the pool's slice `run` (in turn:
// each was last touched a whole pool's traffic ago, so it is out of cache): its seconds. The pool
// is sized for the largest copy asked for so far. Callers hold `mutex`.
std::mutex mutex;
double timed_copy(std::size_t copy_bytes, int threads, int run) {
  static Pool pool;
  // Page-aligned slices of N bytes, enough of them that the buffers exceed twice the cache.
  const std::size_t slice = round_up(copy_bytes, kPage);
  const std::size_t wanted = std::max({2 * last_level_cache_bytes(), 2 * slice, kPage});
  pool.reserve(round_up(std::min(wanted, std::max(kMaxBuffer, 2 * slice)), kHugePage));
  const std::size_t slices = std::max<std::size_t>(1, pool.bytes / slice);
  const std::size_t offset = std::size_t(run) % slices * slice;
  benchmark::ClobberMemory();
  const auto start = std::chrono::steady_clock::now();
  parallel_memcpy(pool.dst.get() + offset, pool.src.get() + offset, copy_bytes, threads);
  benchmark::ClobberMemory();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  benchmark::DoNotOptimize(pool.dst.get());
  return seconds;
}

}  // namespace

const MemcpyBandwidth& memcpy_bandwidth(std::size_t copy_bytes, int threads, int runs) {
  static std::map<std::tuple<std::size_t, int, int>, MemcpyBandwidth> cache;
  if (threads <= 0) threads = default_threads();
  runs = std::max(1, runs);
  copy_bytes = std::max<std::size_t>(copy_bytes, 1);
  std::lock_guard lock(mutex);
  auto key = std::make_tuple(copy_bytes, threads, runs);
  if (auto found = cache.find(key); found != cache.end()) return found->second;

  double best = 0;
  for (int r = 0; r < runs; ++r) {
    const double seconds = timed_copy(copy_bytes, threads, r);
    if (r == 0 || seconds < best) best = seconds;
  }

  MemcpyBandwidth result;
  result.copy_bytes = copy_bytes;
  result.threads = threads;
  result.runs = runs;
  result.best_seconds = best;
  result.bytes_per_second = best > 0 ? 2.0 * double(copy_bytes) / best : 0.0;
  return cache.emplace(key, result).first->second;
}

PairedRoofline::PairedRoofline(std::int64_t traffic_bytes, int threads)
    : traffic_bytes_(traffic_bytes), threads_(threads <= 0 ? default_threads() : threads) {}

void PairedRoofline::reference() {
  double seconds = 0;
  {
    std::lock_guard lock(mutex);
    seconds =
        timed_copy(std::max<std::size_t>(std::size_t(traffic_bytes_) / 2, 1), threads_, copies_++);
  }
  if (copies_ == 1 || seconds < best_copy_) best_copy_ = seconds;
}

void PairedRoofline::set_counters(benchmark::State& state) const {
  set_traffic_counters(state, traffic_bytes_, threads_);
  if (best_ <= 0 || best_copy_ <= 0) return;
  state.counters["best_ms"] = best_ * 1e3;
  state.counters["memcpy_best_bw"] =
      benchmark::Counter(double(traffic_bytes_) / best_copy_, benchmark::Counter::kDefaults,
                         benchmark::Counter::OneK::kIs1024);
  // Both sides are traffic / best time, so the ratio is the reference's best time over ours.
  state.counters["roofline_best"] = best_copy_ / best_;
}

void set_traffic_counters(benchmark::State& state, std::int64_t traffic_bytes, int threads) {
  if (traffic_bytes <= 0) return;
  state.SetBytesProcessed(std::int64_t(state.iterations()) * traffic_bytes);
  const MemcpyBandwidth& reference = memcpy_bandwidth(std::size_t(traffic_bytes) / 2, threads);
  if (reference.bytes_per_second <= 0) return;
  // traffic * iterations / time / reference: an iteration-invariant rate divided by a constant.
  state.counters["roofline"] =
      benchmark::Counter(double(traffic_bytes) / reference.bytes_per_second,
                         benchmark::Counter::kIsIterationInvariantRate);
  state.counters["memcpy_bw"] = benchmark::Counter(
      reference.bytes_per_second, benchmark::Counter::kDefaults, benchmark::Counter::OneK::kIs1024);
}

}  // namespace crease::bench
