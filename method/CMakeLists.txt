# SPDX-License-Identifier: Apache-2.0
# The method's set-up shared by the two front ends: what `crease` (from files) and the OpenFX
# bundle (from clips) both do before and around a nodes/ call, so that a node's output equals its
# command's because both run this code.
add_library(crease_method STATIC
  expression_blend.cpp
  expression_solve.cpp
  intensity_range_choice.cpp
  light_choice.cpp
  prior_shape.cpp
  working_photo.cpp)
target_link_libraries(crease_method PUBLIC crease_io crease_nodes)
