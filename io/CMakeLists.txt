# SPDX-License-Identifier: Apache-2.0
# Everything that touches a file: images (OpenImageIO), colour (OpenColorIO), the atomic writer.
add_library(crease_io STATIC
  atomic_directory.cpp
  atomic_output.cpp
  camera_file.cpp
  colour.cpp
  display_image.cpp
  image_file.cpp
  light_file.cpp)
target_link_libraries(crease_io
  PUBLIC crease_nodes OpenImageIO::OpenImageIO
  PRIVATE OpenColorIO::OpenColorIO ${CMAKE_DL_LIBS})
target_compile_definitions(crease_io PRIVATE CREASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Detail maps and the expression space (issue #4): markers, EXAMPLES.json, WEIGHTS.json, frames.
target_sources(crease_io PRIVATE
  data_image_file.cpp
  example_blend.cpp
  example_solver.cpp
  examples_file.cpp
  frame_set.cpp
  json_file.cpp
  marker_file.cpp
  weights_file.cpp)

# Markers to 3D (issue #5): the triangulation report.
target_sources(crease_io PRIVATE triangulation_report.cpp)
target_link_libraries(crease_io PUBLIC nlohmann_json::nlohmann_json)

# Meshes (tinyobjloader lives here only) and the fit's landmarks (issue #5).
target_sources(crease_io PRIVATE
  landmarks_file.cpp
  mesh_file.cpp
  number_text.cpp
  obj_scan.cpp)
target_link_libraries(crease_io PRIVATE tinyobjloader::tinyobjloader_double)

# Pipeline graphs (issue #8): GRAPH.json.
target_sources(crease_io PRIVATE pipeline_graph.cpp)
