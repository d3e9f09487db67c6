// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace crease {

/// What a program run by run_program did.
struct ProgramResult {
  bool started = false;  ///< false: it could not be started (not installed); `err` says why
  int status = -1;       ///< exit status; 128 + the signal when a signal ended it
  std::string out, err;  ///< everything it wrote to stdout and stderr
};

/// Runs `argv` (argv[0] looked up on PATH) with stdin from /dev/null and its output captured
/// (files, so neither stream is a terminal), and waits for it: how `crease farm` calls sbatch,
/// scontrol and sacct, and how the tests run `crease`. `environment` ("NAME=value" entries)
/// replaces the caller's when given. The program gets the termination signals back
/// (cli/runtime/termination.h blocks them in Crease's own threads, and a blocked mask would be
/// inherited).
ProgramResult run_program(const std::vector<std::string>& argv,
                          const std::optional<std::vector<std::string>>& environment = {});

}  // namespace crease
