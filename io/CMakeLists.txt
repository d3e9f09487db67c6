# SPDX-License-Identifier: Apache-2.0
# Everything that touches a file: images (OpenImageIO), colour (OpenColorIO), the atomic writer.
add_library(crease_io STATIC
  atomic_output.cpp
  colour.cpp
  image_file.cpp
  light_file.cpp)
target_link_libraries(crease_io
  PUBLIC crease_nodes OpenImageIO::OpenImageIO
  PRIVATE OpenColorIO::OpenColorIO ${CMAKE_DL_LIBS})
target_compile_definitions(crease_io PRIVATE CREASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
