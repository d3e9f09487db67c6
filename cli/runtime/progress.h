// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace crease {

/// Progress of one subcommand, on stderr: a redrawn bar when stderr is a terminal, otherwise one
/// line per finished unit of work ("convert 2/3 66% colour ACEScg -> sRGB - Texture 0.12s"), which
/// is what farm logs and the pipeline runner read.
class Progress {
 public:
  Progress(std::string task, std::int64_t total_units, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// One unit of work is done; `what` says which.
  void step(std::string_view what);
  /// Where a long unit has got to ("refine: level 1, iteration 40"), without finishing it: the
  /// current count with `what`, at most every 10 s on a non-terminal (a log line each) and every
  /// 0.2 s on a terminal, so that callers may call it as often as they like.
  void note(std::string_view what);

 private:
  void print(std::string_view what, double unit_seconds, double total_seconds);

  std::string task_;
  std::int64_t total_, done_ = 0;
  bool quiet_, terminal_;
  std::chrono::steady_clock::time_point start_, last_, last_line_;
};

}  // namespace crease
