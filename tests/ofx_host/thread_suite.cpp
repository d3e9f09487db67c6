// SPDX-License-Identifier: Apache-2.0
// The test host's multithread suite: multiThread runs the function on `threads` new threads
// (2 by default), each knowing its index; mutexes are recursive, as the specification asks.
#include <mutex>
#include <thread>
#include <vector>

#include "tests/ofx_host/host_state.h"

namespace crease::test::ofx_host {
namespace {

thread_local unsigned int t_index = 0;
thread_local bool t_spawned = false;

OfxStatus multi_thread(OfxThreadFunctionV1* fn, unsigned int n, void* arg) {
  if (!fn) return kOfxStatErrBadHandle;
  if (n == 0) return kOfxStatOK;
  RenderContext* render = current_render();
  std::vector<std::thread> threads;
  for (unsigned int i = 0; i < n; ++i)
    threads.emplace_back([=] {
      t_index = i;
      t_spawned = true;
      current_render() = render;
      fn(i, n, arg);
    });
  for (std::thread& t : threads) t.join();
  return kOfxStatOK;
}

OfxStatus num_cpus(unsigned int* n) {
  if (!n) return kOfxStatErrBadHandle;
  *n = host_state().threads;
  return kOfxStatOK;
}

OfxStatus thread_index(unsigned int* i) {
  if (!i) return kOfxStatErrBadHandle;
  *i = t_index;
  return kOfxStatOK;
}

int is_spawned() {
  return t_spawned ? 1 : 0;
}

OfxStatus mutex_create(OfxMutexHandle* m, int lock_count) {
  if (!m) return kOfxStatErrBadHandle;
  auto* mutex = new std::recursive_mutex;
  for (int i = 0; i < lock_count; ++i) mutex->lock();
  *m = reinterpret_cast<OfxMutexHandle>(mutex);
  return kOfxStatOK;
}
std::recursive_mutex* mutex_of(OfxMutexHandle m) {
  return reinterpret_cast<std::recursive_mutex*>(m);
}
OfxStatus mutex_destroy(OfxMutexHandle m) {
  delete mutex_of(m);
  return kOfxStatOK;
}
OfxStatus mutex_lock(OfxMutexHandle m) {
  mutex_of(m)->lock();
  return kOfxStatOK;
}
OfxStatus mutex_unlock(OfxMutexHandle m) {
  mutex_of(m)->unlock();
  return kOfxStatOK;
}
OfxStatus mutex_try_lock(OfxMutexHandle m) {
  return mutex_of(m)->try_lock() ? kOfxStatOK : kOfxStatFailed;
}

const OfxMultiThreadSuiteV1 kSuite{multi_thread, num_cpus,     thread_index,
                                   is_spawned,   mutex_create, mutex_destroy,
                                   mutex_lock,   mutex_unlock, mutex_try_lock};

}  // namespace

const OfxMultiThreadSuiteV1* multithread_suite() {
  return &kSuite;
}

}  // namespace crease::test::ofx_host
