# SPDX-License-Identifier: Apache-2.0
# The algorithms: pixel views and images, image operations, expression space, geometry.
# Depends on Eigen, TBB and fmt only: no files, no hosts, no global state.
add_library(crease_nodes STATIC
  angular_error.cpp
  apply_detail.cpp
  bilateral_normals.cpp
  blob_detection.cpp
  blend_detail.cpp
  camera.cpp
  contact_sheet.cpp
  copy_channels.cpp
  depth_normals.cpp
  expression_weights.cpp
  image.cpp
  gradient_rows.cpp
  image_gradient.cpp
  image_view.cpp
  integrability.cpp
  intensity_range.cpp
  lambertian.cpp
  leave_one_out.cpp
  light_direction.cpp
  light_estimation.cpp
  luminance.cpp
  marker_naming.cpp
  marker_score.cpp
  markers.cpp
  normal_difference.cpp
  normal_integration.cpp
  photometric_stereo.cpp
  pixel_domain.cpp
  rigid_alignment.cpp
  sfs_formula_avx2.cpp
  sfs_formula_avx512.cpp
  sfs_refinement.cpp
  shape_from_shading.cpp
  silhouette_normals.cpp
  simplex_qp.cpp
  sparse_spd_solve.cpp
  sphere_quadratic.cpp
  triangulation.cpp
  weight_sequence.cpp)
# The AVX-512 copy of the shape-from-shading kernel; sfs_formula_avx2.cpp runs it only on CPUs
# that have x86-64-v4, and it gives the same bits as the AVX2 one (nodes/sfs_formula.h).
set_source_files_properties(sfs_formula_avx512.cpp PROPERTIES COMPILE_OPTIONS -march=x86-64-v4)
target_link_libraries(crease_nodes PUBLIC crease::options Eigen3::Eigen TBB::tbb fmt::fmt)

# Meshes, tangent frames, fitting and baking (issue #5).
target_sources(crease_nodes PRIVATE
  bake.cpp
  bilinear_sample.cpp
  depth_buffer.cpp
  face_fit.cpp
  fan_triangles.cpp
  mesh.cpp
  mesh_shading.cpp
  parametric_mesh.cpp
  tangent_frame.cpp
  thin_plate_spline.cpp
  triangle_raster.cpp
  uv_padding.cpp)
