// SPDX-License-Identifier: Apache-2.0
#include "cli/runtime/termination.h"

#include <csignal>
#include <cstdio>
#include <thread>

#include <fmt/format.h>
#include <pthread.h>

#include "io/atomic_output.h"

namespace crease {

namespace {

sigset_t termination_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  return set;
}

[[noreturn]] void wait_and_stop(sigset_t set) {
  int signal = 0;
  while (sigwait(&set, &signal) != 0) {
  }
  const std::size_t removed = remove_unfinished_temporaries();
  fmt::print(stderr, "\ncrease: stopped by {}; removed {} unfinished output{}\n",
             sigabbrev_np(signal) ? fmt::format("SIG{}", sigabbrev_np(signal)) : "a signal",
             removed, removed == 1 ? "" : "s");
  std::fflush(stderr);
  // End by the signal itself: default action, unblocked in this thread, sent to this thread.
  std::signal(signal, SIG_DFL);
  sigset_t one;
  sigemptyset(&one);
  sigaddset(&one, signal);
  pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
  std::raise(signal);
  std::_Exit(128 + signal);  // not reached
}

}  // namespace

void stop_cleanly_on_termination_signals() {
  sigset_t set = termination_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread(wait_and_stop, set).detach();
}

}  // namespace crease
