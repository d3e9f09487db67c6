// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace crease {

/// Runs `crease ARGS...` inside this process (cli/runtime/operations.h; `args`: the subcommand
/// first, no program name), for a fixed list of command lines, the demo's. (`crease run` runs a
/// graph's steps the same way through StepCommands, cli/runtime/step_command.h, which also binds a
/// step's files.)
///
/// The step's stderr (its progress lines and reports) is appended to `log` after a `$ crease
/// ...` line, and stderr is restored afterwards. Errors propagate with their kind, their message
/// prefixed by the command; an argument list the subcommands do not accept is a Processing error
/// (the caller built it).
void run_command(const std::vector<std::string>& args, const std::filesystem::path& log);

}  // namespace crease
