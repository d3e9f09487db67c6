// SPDX-License-Identifier: Apache-2.0
#pragma once

// Runs the built `crease` program (CREASE_EXE) as users and scripts do: posix_spawn, no shell
// (cli/runtime/program.h, the code `crease farm` runs Slurm's commands with).

#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli/runtime/program.h"
#include "tests/test_files.h"

extern char** environ;

namespace crease::test {

struct RunResult {
  int code = -1;  ///< exit status; 128 + signal when killed by one
  std::string out, err;
};

inline std::ostream& operator<<(std::ostream& os, const RunResult& r) {
  return os << "exit " << r.code << "\n--- stdout ---\n" << r.out << "--- stderr ---\n" << r.err;
}

/// Runs `crease args...` with stdin from /dev/null and stdout, stderr captured (files, so neither
/// is a terminal). The environment is the test's, minus $OCIO: expectations use the shipped config.
inline RunResult run_crease(const std::vector<std::string>& args) {
  std::vector<std::string> argv{CREASE_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<std::string> environment;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OCIO=", 5) != 0) environment.emplace_back(*e);
  const ProgramResult r = run_program(argv, environment);
  if (!r.started) return {-1, r.out, "posix_spawn failed: " + r.err};
  return {r.status, r.out, r.err};
}

/// True when `folder` holds an output's temporary (a command that failed left it behind).
inline bool has_temporary(const std::filesystem::path& folder) {
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().filename().string().find(".crease-tmp") != std::string::npos) return true;
  return false;
}

/// `crease args` must fail with exit 2 and a message holding every needle, leaving no output
/// and no temporary beside it.
inline void expect_bad_input(const std::vector<std::string>& args,
                             const std::filesystem::path& output,
                             const std::vector<std::string>& needles) {
  RunResult r = run_crease(args);
  EXPECT_EQ(r.code, 2) << r;
  for (const std::string& needle : needles)
    EXPECT_NE(r.err.find(needle), std::string::npos) << "'" << needle << "' not in\n" << r;
  EXPECT_FALSE(std::filesystem::exists(output)) << r;
  EXPECT_FALSE(has_temporary(output.parent_path())) << r;
}

}  // namespace crease::test
