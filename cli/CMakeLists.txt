# SPDX-License-Identifier: Apache-2.0
# The `crease` command: one file per subcommand, each a short translation to io/ and nodes/ calls.
add_subdirectory(pipeline)
add_subdirectory(sample)
# Running another program with its output captured: `crease farm` and the CLI tests share it.
add_library(crease_program STATIC program.cpp)
target_link_libraries(crease_program PUBLIC crease_options)
add_executable(crease
  convert.cpp
  info.cpp
  main.cpp
  number_checks.cpp
  progress.cpp
  sfs.cpp
  working_photo.cpp)
# Detail maps and the expression space (issue #4).
target_sources(crease PRIVATE
  apply.cpp
  blend.cpp
  diff.cpp
  solve.cpp)
# Markers to 3D (issue #5).
target_sources(crease PRIVATE
  markers.cpp
  triangulate.cpp)
# Meshes: fitting and baking (issue #5).
target_sources(crease PRIVATE
  bake.cpp
  fit.cpp)
# The renderer (issue #6).
target_sources(crease PRIVATE render.cpp)
target_link_libraries(crease PRIVATE crease_renderer)
# Pipelines and the farm (issue #8).
target_sources(crease PRIVATE
  commands.cpp
  farm.cpp
  operations.cpp
  run.cpp
  step_command.cpp
  termination.cpp)
target_link_libraries(crease PRIVATE crease_pipeline crease_program)
# The sample capture and the demo (issue #8).
target_sources(crease PRIVATE
  command_runner.cpp
  demo.cpp
  demo_method.cpp
  demo_report.cpp
  sample_capture.cpp)
target_link_libraries(crease PRIVATE crease_sample)
target_link_libraries(crease PRIVATE crease_io CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
install(TARGETS crease RUNTIME DESTINATION bin)
