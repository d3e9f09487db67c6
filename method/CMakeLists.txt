# SPDX-License-Identifier: Apache-2.0
# The method's set-up shared by the front ends: what `crease` (from files), the OpenFX bundle
# (from clips) and the Python package do before and around a nodes/ call, so that a node's or a
# Python call's output equals its command's because they run this code.
add_library(crease_method STATIC
  expression_blend.cpp
  expression_solve.cpp
  formula_refinement.cpp
  intensity_range_choice.cpp
  landmark_matching.cpp
  light_choice.cpp
  map_baking.cpp
  marker_detection.cpp
  normal_denoise.cpp
  photometric_normals.cpp
  prior_shape.cpp
  single_light_normals.cpp
  stereo_markers.cpp
  working_photo.cpp)
target_link_libraries(crease_method PUBLIC crease_io crease_nodes)
