// SPDX-License-Identifier: Apache-2.0
#include "cli/runtime/progress.h"

#include <cstdio>

#include <fmt/format.h>
#include <unistd.h>

namespace crease {

Progress::Progress(std::string task, std::int64_t total_units, bool quiet)
    : task_(std::move(task)),
      total_(total_units > 0 ? total_units : 1),
      quiet_(quiet),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      last_line_(start_) {}

Progress::~Progress() {
  if (terminal_ && !quiet_ && done_ > 0) std::fputc('\n', stderr);
}

void Progress::step(std::string_view what) {
  ++done_;
  if (quiet_) return;
  auto now = std::chrono::steady_clock::now();
  double unit = std::chrono::duration<double>(now - last_).count();
  double total = std::chrono::duration<double>(now - start_).count();
  last_ = last_line_ = now;
  print(what, unit, total);
}

void Progress::note(std::string_view what) {
  if (quiet_) return;
  auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_line_).count() < (terminal_ ? 0.2 : 10.0)) return;
  last_line_ = now;
  print(what, std::chrono::duration<double>(now - last_).count(),
        std::chrono::duration<double>(now - start_).count());
}

void Progress::print(std::string_view what, double unit, double total) {
  int percent = int(100 * done_ / total_);
  if (terminal_) {
    constexpr int width = 30;
    int filled = int(width * done_ / total_);
    fmt::print(stderr, "\r\033[K{} [{}{}] {}/{} {:3}% {:.1f}s  {}", task_, std::string(filled, '#'),
               std::string(width - filled, '.'), done_, total_, percent, total, what);
  } else {
    fmt::print(stderr, "{} {}/{} {}% {} {:.3f}s\n", task_, done_, total_, percent, what, unit);
  }
  std::fflush(stderr);
}

}  // namespace crease
