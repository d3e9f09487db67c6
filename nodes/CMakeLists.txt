# SPDX-License-Identifier: Apache-2.0
# The algorithms: pixel views and images, image operations, expression space, geometry.
# Depends on Eigen and TBB only: no files, no hosts, no global state.
add_library(crease_nodes STATIC
  angular_error.cpp
  copy_channels.cpp
  image.cpp
  image_view.cpp
  lambertian.cpp
  luminance.cpp)
target_link_libraries(crease_nodes PUBLIC crease::options Eigen3::Eigen TBB::tbb fmt::fmt)
# Normal integration and shape-from-shading refinement (issue 3, item 5).
target_sources(crease_nodes PRIVATE
  integrability.cpp
  normal_integration.cpp
  pixel_domain.cpp
  sphere_quadratic.cpp
  sfs_refinement.cpp
  sparse_spd_solve.cpp)
