// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/host_threads.h"

#include <algorithm>
#include <cstdint>
#include <exception>
#include <mutex>

#include <tbb/task_arena.h>

#include "plugin/support/host.h"
#include "plugin/support/status.h"

namespace crease::ofx {
namespace {

struct Bands {
  const Rect* region;
  const std::function<void(const Rect&)>* fn;
  std::mutex mutex;
  std::exception_ptr error;
};

void run_band(unsigned int index, unsigned int count, void* arg) {
  auto& bands = *static_cast<Bands*>(arg);
  const Rect& r = *bands.region;
  const int rows = r.height();
  const Rect band{r.x0, r.y0 + int(std::int64_t(rows) * index / count), r.x1,
                  r.y0 + int(std::int64_t(rows) * (index + 1) / count)};
  if (band.empty()) return;
  try {
    tbb::task_arena one(1);
    one.execute([&] { (*bands.fn)(band); });
  } catch (...) {
    const std::lock_guard lock(bands.mutex);
    if (!bands.error) bands.error = std::current_exception();
  }
}

}  // namespace

void for_each_band(const Rect& region, const std::function<void(const Rect& band)>& fn) {
  if (region.empty()) return;
  const OfxMultiThreadSuiteV1* threads = suites().thread;
  unsigned int cpus = 1;
  if (threads && threads->multiThreadNumCPUs && threads->multiThread &&
      threads->multiThreadNumCPUs(&cpus) != kOfxStatOK)
    cpus = 1;
  if (!threads || !threads->multiThread || cpus <= 1) return fn(region);
  Bands bands{&region, &fn, {}, {}};
  const unsigned int count = std::min(cpus, unsigned(region.height()));
  check(threads->multiThread(&run_band, count, &bands), "multiThread");
  if (bands.error) std::rethrow_exception(bands.error);
}

}  // namespace crease::ofx
