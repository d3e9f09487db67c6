// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CLI/App.hpp>

namespace crease {

/// What every subcommand shares: options that apply to all, and the command line to stamp.
struct CommandContext {
  std::string command_line;  ///< the whole invocation, recorded in every output's metadata
  bool quiet = false;        ///< no progress on stderr
  /// When set, told (units done, units in all) after each unit of work a command counts (`run`:
  /// each step of each frame, skipped or not). It may throw to stop the command there, between
  /// units: every finished unit's outputs are in place, and the exception leaves the command as
  /// thrown.
  std::function<void(std::int64_t done, std::int64_t total)> progress;
};

/// Each subcommand lives in its own file and adds itself to the program with one of these.
void add_info_command(CLI::App& app, CommandContext& context);
void add_convert_command(CLI::App& app, CommandContext& context);
void add_sfs_command(CLI::App& app, CommandContext& context);
// Detail maps.
void add_diff_command(CLI::App& app, CommandContext& context);
void add_apply_command(CLI::App& app, CommandContext& context);
void add_blend_command(CLI::App& app, CommandContext& context);
void add_solve_command(CLI::App& app, CommandContext& context);
// Markers to 3D.
void add_markers_command(CLI::App& app, CommandContext& context);
void add_triangulate_command(CLI::App& app, CommandContext& context);
// Meshes.
void add_fit_command(CLI::App& app, CommandContext& context);
void add_bake_command(CLI::App& app, CommandContext& context);
// The renderer.
void add_render_command(CLI::App& app, CommandContext& context);
void add_lookdev_command(CLI::App& app, CommandContext& context);
// Pipelines and the farm.
void add_run_command(CLI::App& app, CommandContext& context);
void add_farm_command(CLI::App& app, CommandContext& context);
// The sample capture and the demo.
void add_sample_capture_command(CLI::App& app, CommandContext& context);
void add_demo_command(CLI::App& app, CommandContext& context);

/// Every subcommand that works on files, info to sample-capture, in `crease --help`'s order: what
/// `crease` offers, what a pipeline step may name and what the demo runs its steps through
/// (cli/runtime/operations.h); run, farm and demo are added after them by main.
void add_operation_commands(CLI::App& app, CommandContext& context);

/// `args` as one command line a shell would split back into them (words with spaces or shell
/// characters in single quotes), for the `crease:command` stamp and for logs.
std::string command_line_text(const std::vector<std::string>& args);

}  // namespace crease
