// SPDX-License-Identifier: Apache-2.0
#pragma once

// Memory-bandwidth roofline for Crease's benchmarks.
//
// Most image operations in nodes/ stream pixels: they are bound by memory bandwidth, not by
// arithmetic. So a benchmark reports, besides its time, how close it gets to the fastest way this
// machine can move the same bytes: memcpy.
//
// Traffic convention (used everywhere here):
//   "bytes" means bytes READ plus bytes WRITTEN by the operation, counted once each, as the
//   operation must touch them (its inputs' and outputs' sizes), ignoring what the hardware adds
//   (write-allocate reads of destination lines, prefetch overrun). A memcpy of N bytes therefore
//   moves 2N bytes: N read + N written.
//   Both sides of the ratio use the same convention, so the hardware extras cancel as long as the
//   operation stores the way memcpy does. (glibc's memcpy uses non-temporal stores for copies
//   larger than the cache, which skip the write-allocate read; plain loops pay it. An operation
//   written as a plain loop therefore tops out near 2/3 of the memcpy roofline on machines where
//   writes cost a read.)
//
// Counters set by set_traffic_counters():
//   bytes_per_second  traffic / time (Google Benchmark's own counter; printed in binary units,
//                     "1.5G/s" = 1.5 GiB/s)
//   roofline          (traffic / time) / (memcpy traffic / memcpy time): 1.0 means the operation
//                     moves its bytes as fast as memcpy moves the same amount; above 1 means its
//                     working set was (partly) in cache, since the reference is measured from DRAM.
//   memcpy_bw         the reference, in bytes per second of traffic (2N / t)
//
// The rates divide by the benchmark's time: register multi-threaded benchmarks with
// ->UseRealTime(), or the main thread's CPU time is used and the rates are meaningless.

#include <chrono>
#include <cstddef>
#include <cstdint>

#include <benchmark/benchmark.h>

namespace crease::bench {

/// The size of the last-level cache (sysconf), or 32 MiB when the system does not say.
/// Virtual machines may report the host's total; the measurements only need an upper bound.
std::size_t last_level_cache_bytes();

/// Worker threads the reference uses by default: std::thread::hardware_concurrency(), at least 1.
/// Crease's nodes run on TBB, which uses every core by default, so the fair reference does too.
int default_threads();

/// Copies `n` bytes from `src` to `dst` with `threads` threads, each memcpy-ing one contiguous
/// piece (threads <= 1: one memcpy on the calling thread). The reference copy, usable as a
/// benchmark body of its own.
void parallel_memcpy(void* dst, const void* src, std::size_t n, int threads);

/// One memcpy bandwidth measurement.
struct MemcpyBandwidth {
  std::size_t copy_bytes = 0;  ///< N: bytes each timed copy moves from source to destination
  int threads = 1;
  int runs = 0;
  double best_seconds = 0;      ///< the fastest of the runs, for one N-byte copy
  double bytes_per_second = 0;  ///< traffic rate: (N read + N written) / best_seconds
};

/// Measures memcpy of `copy_bytes` bytes with `threads` threads (0: default_threads()), best of
/// `runs`: the best case, as a roofline should be. The source and destination buffers are at
/// least twice the last-level cache and twice `copy_bytes` (capped at 2 GiB each unless
/// `copy_bytes` needs more), on huge pages where the kernel allows, touched and copied once before
/// anything is timed; successive runs copy successive N-byte slices of them, so each timed copy
/// streams from and to DRAM rather than cache. The buffers are kept for the process (first
/// touching gigabytes takes seconds on a VM); each (copy_bytes, threads, runs) is measured once
/// and later calls return the cached result.
const MemcpyBandwidth& memcpy_bandwidth(std::size_t copy_bytes, int threads = 0, int runs = 10);

/// Sets the counters described above on `state`, for an operation that reads and writes
/// `traffic_bytes` bytes per iteration (read + written, see the convention). The reference is
/// memcpy_bandwidth(traffic_bytes / 2, threads): a copy with the same traffic. Call it after the
/// benchmark loop.
void set_traffic_counters(benchmark::State& state, std::int64_t traffic_bytes, int threads = 0);

/// The roofline measured in pairs: each timed iteration of the operation is followed by one
/// reference copy of the same traffic (outside Google Benchmark's timing), and the ratio is the
/// best copy's time over the best iteration's. On a shared VM the memory bandwidth drifts by
/// tens of percent within a minute, so a reference measured once, before or after, can catch a
/// moment the operation never had; paired, both see the same moments, and best against best is
/// what the code can do (as the reference is best of its runs). Counters:
///   best_ms         the fastest iteration
///   memcpy_best_bw  traffic / the fastest reference copy (same units as memcpy_bw)
///   roofline_best   fastest copy's time / fastest iteration's time
/// Google Benchmark's own time and `roofline` (set_traffic_counters) stay the mean iteration.
class PairedRoofline {
 public:
  explicit PairedRoofline(std::int64_t traffic_bytes, int threads = 0);

  /// Times `op()` as one iteration, then one reference copy while `state`'s timer is paused.
  template <class Op>
  void iteration(benchmark::State& state, Op&& op) {
    const auto start = std::chrono::steady_clock::now();
    op();
    benchmark::ClobberMemory();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (best_ <= 0 || seconds < best_) best_ = seconds;
    state.PauseTiming();
    reference();
    state.ResumeTiming();
  }
  /// Sets the counters above, and set_traffic_counters()' mean-based ones, on `state`; call it
  /// after the benchmark loop.
  void set_counters(benchmark::State& state) const;

 private:
  void reference();

  std::int64_t traffic_bytes_;
  int threads_;
  int copies_ = 0;
  double best_ = 0, best_copy_ = 0;
};

}  // namespace crease::bench
