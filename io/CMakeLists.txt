# SPDX-License-Identifier: Apache-2.0
# Everything that touches a file: images (OpenImageIO), colour (OpenColorIO), meshes
# (tinyobjloader, here only), markers, cameras, lights, EXAMPLES.json, WEIGHTS.json, landmarks,
# graphs, frame sets and tokens, the triangulation report, and the atomic writer.
add_library(crease_io STATIC
  atomic_directory.cpp
  atomic_output.cpp
  camera_file.cpp
  colour.cpp
  colour_program.cpp
  data_image_file.cpp
  display_image.cpp
  examples_file.cpp
  exr_structure.cpp
  png_structure.cpp
  frame_set.cpp
  image_file.cpp
  input_file.cpp
  json_file.cpp
  landmarks_file.cpp
  light_file.cpp
  marker_file.cpp
  mesh_file.cpp
  message_value.cpp
  number_text.cpp
  obj_scan.cpp
  pipeline_graph.cpp
  text_list.cpp
  triangulation_report.cpp
  weights_file.cpp)
target_link_libraries(crease_io
  PUBLIC crease_nodes OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json
  PRIVATE OpenColorIO::OpenColorIO tinyobjloader::tinyobjloader_double ${CMAKE_DL_LIBS})
target_compile_definitions(crease_io PRIVATE CREASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
crease_fuzz_coverage(TARGETS crease_io)
