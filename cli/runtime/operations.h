// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <CLI/App.hpp>

#include "cli/runtime/command.h"

namespace crease {

/// The subcommands `crease` offers (add_operation_commands) with the context their callbacks
/// use, for one command line run inside this process: a `crease run` step
/// (cli/runtime/step_command.h), a demo command (cli/runtime/command_runner.h). A fresh set for
/// each line, so a line run this way is exactly what it does in a shell: the same checks, defaults,
/// messages and outputs, and the outputs record the line.
///
/// In-process rather than a child process per line: a child pays OpenImageIO's start-up (about
/// 0.4 s) for every frame and step, more than many steps take; termination signals remove every
/// unfinished output's temporary in either design (cli/runtime/termination.h); what a child would
/// add, that one line's crash spares the others, a farm's retry of the task gives too.
class Operations {
 public:
  /// `with_run`: `crease run` as well, for a whole graph run in this process (the Python
  /// package's crease.run); a graph's steps cannot name it (StepCommands refuses `run`).
  explicit Operations(bool with_run = false);
  Operations(const Operations&) = delete;
  Operations& operator=(const Operations&) = delete;

  /// The subcommands, for reading their options (a set that has parsed a line is spent).
  CLI::App& app() { return app_; }

  /// Parses `args` (the op's words first, no program name) and runs the op, progress lines off
  /// when `quiet`, the line recorded as operation_line(args), `progress` as the op's
  /// CommandContext::progress. Throws CLI::ParseError for a line the subcommands do not accept,
  /// and what the op (or `progress`) throws.
  void run(const std::vector<std::string>& args, bool quiet,
           std::function<void(std::int64_t, std::int64_t)> progress = {});
  /// Parses `args` without running anything: CLI::ParseError for what the subcommand objects to
  /// (a missing required argument, a value out of range).
  void check(const std::vector<std::string>& args);

 private:
  void parse(const std::vector<std::string>& args);

  CommandContext context_;  // outlives the app's callbacks, which hold it
  CLI::App app_;
};

/// `crease ARGS...` as one shell line (command_line_text): what outputs and logs record.
std::string operation_line(const std::vector<std::string>& args);

}  // namespace crease
