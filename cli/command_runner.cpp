// SPDX-License-Identifier: Apache-2.0
#include "cli/command_runner.h"

#include <cstdio>

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include "cli/command.h"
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
  std::vector<std::string> line{"crease"};
  line.insert(line.end(), args.begin(), args.end());
  CommandContext context;
  context.command_line = command_line_text(line);
  CLI::App app;
  app.name("crease");
  app.require_subcommand(1);
  add_operation_commands(app, context);

  std::vector<char*> argv;
  for (std::string& a : line) argv.push_back(a.data());
  const StderrTo redirect(log);
  fmt::print(stderr, "$ {}\n", context.command_line);
  try {
    app.parse(int(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    throw_processing(fmt::format("{}: {}", context.command_line, e.what()));
  } catch (const Error& e) {
    fmt::print(stderr, "crease: error: {}\n", e.what());
    throw Error(e.kind(), fmt::format("{}: {}", context.command_line, e.what()));
  }
}

}  // namespace crease
