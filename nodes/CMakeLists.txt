# SPDX-License-Identifier: Apache-2.0
# The algorithms: pixel views and images, image operations, expression space, geometry.
# Depends on Eigen, TBB and fmt only: no files, no hosts, no global state.
add_library(crease_nodes STATIC
  angular_error.cpp
  bilateral_normals.cpp
  copy_channels.cpp
  depth_normals.cpp
  expression_weights.cpp
  image.cpp
  image_gradient.cpp
  image_view.cpp
  intensity_range.cpp
  lambertian.cpp
  leave_one_out.cpp
  light_direction.cpp
  light_estimation.cpp
  luminance.cpp
  markers.cpp
  photometric_stereo.cpp
  rigid_alignment.cpp
  shape_from_shading.cpp
  silhouette_normals.cpp
  simplex_qp.cpp
  weight_sequence.cpp)
target_link_libraries(crease_nodes PUBLIC crease::options Eigen3::Eigen TBB::tbb fmt::fmt)

# Detail maps (issue #4): difference, apply, blend.
target_sources(crease_nodes PRIVATE
  apply_detail.cpp
  blend_detail.cpp
  normal_difference.cpp)
