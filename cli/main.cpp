// SPDX-License-Identifier: Apache-2.0
// The `crease` command: parses the subcommand, runs it, and turns errors into the exit codes of
// docs/conventions.md, "Exit codes and errors" (0 done, 1 processing error, 2 bad usage or input,
// 75 transient).
#include <cstdio>
#include <new>
#include <optional>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <tbb/global_control.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/termination.h"
#include "nodes/error.h"

namespace {

constexpr int kExitProcessing = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitTransient = 75;

int exit_code(crease::ErrorKind kind) {
  switch (kind) {
    case crease::ErrorKind::BadInput:
      return kExitBadInput;
    case crease::ErrorKind::Transient:
      return kExitTransient;
    default:
      return kExitProcessing;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Before anything starts a thread, so that every thread inherits the blocked signals.
  crease::stop_cleanly_on_termination_signals();

  CLI::App app{
      "Crease: fine facial detail from photos (shape from shading, difference maps, "
      "expression space) and relighting.\nExit codes: 0 done, 1 processing error, "
      "2 bad usage or input, 75 transient (worth retrying)."};
  app.name("crease");
  app.set_version_flag("--version", "crease " CREASE_VERSION);
  app.require_subcommand(1);
  app.fallthrough();

  crease::CommandContext context;
  context.command_line = crease::command_line_text({argv, argv + argc});
  int threads = 0;
  app.add_option("--threads", threads,
                 "Worker threads (default: every core); results are the same "
                 "for any number")
      ->check(crease::kNonNegative);
  app.add_flag("-q,--quiet", context.quiet, "No progress on stderr");

  std::optional<tbb::global_control> thread_limit;
  app.parse_complete_callback([&] {
    if (threads > 0) thread_limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  });

  crease::add_operation_commands(app, context);
  crease::add_run_command(app, context);
  crease::add_farm_command(app, context);
  crease::add_demo_command(app, context);
  crease::require_finite_numbers(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  } catch (const crease::Error& e) {
    fmt::print(stderr, "crease: error: {}\n", e.what());
    return exit_code(e.kind());
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "crease: error: out of memory\n");
    return kExitTransient;
  } catch (const std::exception& e) {
    fmt::print(stderr, "crease: error: {}\n", e.what());
    return kExitProcessing;
  }
  return 0;
}
