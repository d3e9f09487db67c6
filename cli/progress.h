// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace crease {

/// Progress of one subcommand, on stderr: a redrawn bar when stderr is a terminal, otherwise one
/// line per finished unit of work ("convert 2/3 67% colour ACEScg -> sRGB - Texture 0.12s"), which
/// is what farm logs and the pipeline runner read.
class Progress {
 public:
  Progress(std::string task, std::int64_t total_units, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// One unit of work is done; `what` says which.
  void step(std::string_view what);

 private:
  std::string task_;
  std::int64_t total_, done_ = 0;
  bool quiet_, terminal_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace crease
