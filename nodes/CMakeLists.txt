# SPDX-License-Identifier: Apache-2.0
# The algorithms: pixel views and images, image operations, expression space, geometry.
# Depends on Eigen and TBB only: no files, no hosts, no global state.
add_library(crease_nodes STATIC
  angular_error.cpp
  copy_channels.cpp
  image.cpp
  image_view.cpp
  lambertian.cpp
  luminance.cpp
  markers.cpp)
target_link_libraries(crease_nodes PUBLIC crease::options Eigen3::Eigen TBB::tbb fmt::fmt)
# The expression space's maths: stabilization, the simplex QP, sequences, regions, evaluation.
target_sources(crease_nodes PRIVATE
  expression_weights.cpp
  leave_one_out.cpp
  rigid_alignment.cpp
  simplex_qp.cpp
  weight_sequence.cpp)
