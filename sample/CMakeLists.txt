# SPDX-License-Identifier: Apache-2.0
# The bundled sample capture: a procedural face, its markers, expressions and wrinkles, cameras
# and a calibrated light, photographed by the renderer; `crease sample-capture` writes it and
# `crease demo` runs the method on it.
add_library(crease_sample STATIC
  camera_noise.cpp
  capture_rig.cpp
  expressions.cpp
  face_model.cpp
  marker_paint.cpp
  sample_capture.cpp)
target_link_libraries(crease_sample PUBLIC crease_renderer crease_evaluation crease_io crease_nodes)
