# SPDX-License-Identifier: Apache-2.0
# Lookdev runs: a scene's material variants under a rig of lighting conditions and cameras, each
# rendered on geometry built once per set of meshes, a labelled contact sheet, the differences
# from a reference and the HTML report. No CLI11: cli/commands/lookdev.cpp maps options onto
# run_lookdev().
add_library(crease_lookdev STATIC graph.cpp lookdev.cpp paths.cpp reference.cpp report.cpp)
target_link_libraries(crease_lookdev PUBLIC crease_renderer crease_io crease_nodes
                      PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
