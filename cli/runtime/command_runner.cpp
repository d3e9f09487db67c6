// SPDX-License-Identifier: Apache-2.0
#include "cli/runtime/command_runner.h"

#include <cstdio>

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include "cli/runtime/operations.h"
#include "nodes/error.h"

namespace crease {
namespace {

// Sends stderr to a file for the lifetime of the object.
class StderrTo {
 public:
  explicit StderrTo(const std::filesystem::path& file) {
    std::fflush(stderr);
    const int fd = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw_processing(fmt::format("{}: cannot open the log", file.string()));
    saved_ = ::dup(STDERR_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  ~StderrTo() {
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
  }
  StderrTo(const StderrTo&) = delete;
  StderrTo& operator=(const StderrTo&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace

void run_command(const std::vector<std::string>& args, const std::filesystem::path& log) {
  const std::string line = operation_line(args);
  const StderrTo redirect(log);
  fmt::print(stderr, "$ {}\n", line);
  try {
    Operations().run(args, false);
  } catch (const CLI::ParseError& e) {
    throw_processing(fmt::format("{}: {}", line, e.what()));
  } catch (const Error& e) {
    fmt::print(stderr, "crease: error: {}\n", e.what());
    throw Error(e.kind(), fmt::format("{}: {}", line, e.what()));
  }
}

}  // namespace crease
