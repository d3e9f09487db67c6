# SPDX-License-Identifier: Apache-2.0
# Lookdev runs: a scene's variants under a rig of lighting conditions and cameras, each rendered
# on geometry built once per set of meshes, a labelled contact sheet, the differences from a
# reference, the HTML report and the farm graph. No CLI11: cli/commands/lookdev.cpp maps options
# onto run_lookdev().
find_package(ZLIB REQUIRED)

# The report's static page (lookdev/report/*) as char arrays in a generated header, so that the
# program writes it without the source tree.
set(CREASE_REPORT_ASSETS
  ${CMAKE_CURRENT_SOURCE_DIR}/report/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/report/report.js
  ${CMAKE_CURRENT_SOURCE_DIR}/report/report.css)
set(CREASE_REPORT_ASSETS_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/lookdev/report_assets.h)
add_custom_command(
  OUTPUT ${CREASE_REPORT_ASSETS_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CREASE_REPORT_ASSETS_HEADER}
          "-DASSETS=${CREASE_REPORT_ASSETS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${CREASE_REPORT_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the lookdev report's page"
  VERBATIM)

add_library(crease_lookdev STATIC display_lut.cpp graph.cpp lookdev.cpp paths.cpp reference.cpp
            report.cpp report_data.cpp ${CREASE_REPORT_ASSETS_HEADER})
target_include_directories(crease_lookdev PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(crease_lookdev PUBLIC crease_renderer crease_io crease_nodes
                      PRIVATE nlohmann_json::nlohmann_json fmt::fmt ZLIB::ZLIB Imath::Imath)
