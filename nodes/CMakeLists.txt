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
  markers.cpp
  photometric_stereo.cpp)
target_link_libraries(crease_nodes PUBLIC crease::options Eigen3::Eigen TBB::tbb fmt::fmt)

# Detail maps (issue #4): difference, apply, blend.
target_sources(crease_nodes PRIVATE
  apply_detail.cpp
  blend_detail.cpp
  normal_difference.cpp)
