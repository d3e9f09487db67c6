// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace crease {

/// Runs `crease ARGS...` inside this process: a fresh set of the subcommands
/// add_operation_commands() builds parses `args` (the subcommand first, no program name) and runs
/// it, so a step run this way is exactly what the same command line does in a shell, and its
/// outputs record that command line. (`crease run` runs a graph's steps the same way through
/// StepCommands, cli/step_command.h, which also binds a step's files; this is for a fixed list of
/// command lines, the demo's.)
///
/// The step's stderr (its progress lines and reports) is appended to `log` after a `$ crease
/// ...` line, and stderr is restored afterwards. Errors propagate with their kind, their message
/// prefixed by the command; an argument list the subcommands do not accept is a Processing error
/// (the caller built it).
void run_command(const std::vector<std::string>& args, const std::filesystem::path& log);

}  // namespace crease
