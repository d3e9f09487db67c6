# SPDX-License-Identifier: Apache-2.0
# The `crease` command: cli/commands/ holds one file per subcommand, each a short translation from
# options to method/, io/, nodes/ and renderer/ calls; cli/runtime/ what they share (the command
# list, progress, number checks, running a command line in this process, pipeline steps, signals).
# Running another program with its output captured: `crease farm` and the CLI tests share it.
add_library(crease_program STATIC runtime/program.cpp)
target_link_libraries(crease_program PUBLIC crease_options)
# Every subcommand and what runs them, as a library: the program is main.cpp on it, and the
# fuzz target of pipeline steps (tests/fuzz) parses step command lines with the same code.
add_library(crease_cli STATIC
  runtime/command_list.cpp
  runtime/command_runner.cpp
  runtime/number_checks.cpp
  runtime/operations.cpp
  runtime/progress.cpp
  runtime/step_command.cpp
  runtime/termination.cpp
  commands/apply.cpp
  commands/bake.cpp
  commands/blend.cpp
  commands/convert.cpp
  commands/demo.cpp
  commands/demo_method.cpp
  commands/demo_report.cpp
  commands/diff.cpp
  commands/farm.cpp
  commands/fit.cpp
  commands/info.cpp
  commands/lookdev.cpp
  commands/markers.cpp
  commands/render.cpp
  commands/run.cpp
  commands/sample_capture.cpp
  commands/sfs.cpp
  commands/solve.cpp
  commands/triangulate.cpp)
target_link_libraries(crease_cli PUBLIC
  crease_method crease_lookdev crease_renderer crease_pipeline crease_program crease_sample crease_evaluation
  crease_io CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
add_executable(crease main.cpp)
target_link_libraries(crease PRIVATE crease_cli)
install(TARGETS crease RUNTIME DESTINATION bin)
crease_fuzz_coverage(TARGETS crease_cli)
