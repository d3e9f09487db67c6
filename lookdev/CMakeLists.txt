# SPDX-License-Identifier: Apache-2.0
# Lookdev runs: a scene's material variants under a rig of lighting conditions, each pair
# rendered on geometry built once, a labelled contact sheet and the differences from a reference
# variant. No CLI11: cli/commands/lookdev.cpp maps options onto run_lookdev().
add_library(crease_lookdev STATIC lookdev.cpp)
target_link_libraries(crease_lookdev PUBLIC crease_renderer crease_io crease_nodes
                      PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
