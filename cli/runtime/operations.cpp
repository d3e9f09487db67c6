// SPDX-License-Identifier: Apache-2.0
#include "cli/runtime/operations.h"

#include <utility>

#include <CLI/CLI.hpp>

#include "cli/runtime/number_checks.h"

namespace crease {
namespace {

/// Thrown by the root's parse-complete callback, which CLI11 runs after every check of the
/// command line and before any subcommand's callback: parsing then checks and runs nothing.
/// (Replacing the subcommands' callbacks instead would free the option storage they own while
/// the parse still writes to it.)
struct ParsedOnly {};

}  // namespace

Operations::Operations(bool with_run) {
  app_.name("crease");
  app_.require_subcommand(1);
  add_operation_commands(app_, context_);
  if (with_run) add_run_command(app_, context_);
  require_finite_numbers(app_);
}

void Operations::run(const std::vector<std::string>& args, bool quiet,
                     std::function<void(std::int64_t, std::int64_t)> progress) {
  context_.command_line = operation_line(args);
  context_.quiet = quiet;
  context_.progress = std::move(progress);
  parse(args);
}

void Operations::check(const std::vector<std::string>& args) {
  app_.parse_complete_callback([] { throw ParsedOnly{}; });
  try {
    parse(args);
  } catch (const ParsedOnly&) {
  }
}

void Operations::parse(const std::vector<std::string>& args) {
  app_.parse(std::vector<std::string>(args.rbegin(), args.rend()));  // CLI11 pops from the back
}

std::string operation_line(const std::vector<std::string>& args) {
  std::vector<std::string> line{"crease"};
  line.insert(line.end(), args.begin(), args.end());
  return command_line_text(line);
}

}  // namespace crease
