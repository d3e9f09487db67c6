// SPDX-License-Identifier: Apache-2.0
// The list of subcommands that work on files, shared by main, the pipeline runner and the demo.

#include "cli/runtime/command.h"

namespace crease {

void add_operation_commands(CLI::App& app, CommandContext& context) {
  add_info_command(app, context);
  add_convert_command(app, context);
  add_sfs_command(app, context);
  add_diff_command(app, context);
  add_apply_command(app, context);
  add_blend_command(app, context);
  add_solve_command(app, context);
  add_markers_command(app, context);
  add_triangulate_command(app, context);
  add_fit_command(app, context);
  add_bake_command(app, context);
  add_render_command(app, context);
  add_lookdev_command(app, context);
  add_sample_capture_command(app, context);
}

std::string command_line_text(const std::vector<std::string>& args) {
  std::string line;
  for (const std::string& arg : args) {
    const bool plain = !arg.empty() && arg.find_first_of(" \t\"'\\$") == std::string::npos;
    line += (line.empty() ? "" : " ") + (plain ? arg : "'" + arg + "'");
  }
  return line;
}

}  // namespace crease
