# SPDX-License-Identifier: Apache-2.0
# Ground truth and its measures, for the tests, the benchmarks, the sample capture and the demo's
# report: Lambertian renders, normals of depth maps, angular error, the expression space's
# leave-one-out table, meshes of parametrised surfaces. Nothing a user's job runs.
add_library(crease_evaluation STATIC
  angular_error.cpp
  depth_normals.cpp
  detail_error.cpp
  lambertian.cpp
  leave_one_out.cpp
  parametric_mesh.cpp
  relight_error.cpp)
target_link_libraries(crease_evaluation PUBLIC crease_nodes)
