# SPDX-License-Identifier: Apache-2.0
# The algorithms on plain pixel views and meshes, one folder per subject (docs/architecture.md
# draws which subject may include which). Depends on Eigen, TBB and fmt only: no files, no hosts,
# no global state.
add_library(crease_nodes STATIC)
target_link_libraries(crease_nodes PUBLIC crease::options Eigen3::Eigen TBB::tbb fmt::fmt)
target_precompile_headers(crease_nodes PRIVATE <algorithm> <cmath> <vector> <Eigen/Core>
                          <fmt/format.h>)

# What every subject shares: UTF-8 decoding (text drawn into images, text checked for files).
target_sources(crease_nodes PRIVATE utf8.cpp)

# Image basics: views, images, channels, luminance, the gradient, sampling, text, the contact sheet,
# image differences (ꟻLIP, relative RMSE, PSNR).
target_sources(crease_nodes PRIVATE
  image/bilinear_sample.cpp
  image/bitmap_text.cpp
  image/box_reduce.cpp
  image/channel_arithmetic.cpp
  image/contact_sheet.cpp
  image/copy_channels.cpp
  image/flip.cpp
  image/gradient.cpp
  image/heat_map.cpp
  image/gradient_stream.cpp
  image/image.cpp
  image/image_error.cpp
  image/image_view.cpp
  image/luminance.cpp
  image/mask_weight.cpp
  image/normal_encoding.cpp
  image/pixel_difference.cpp
  image/same_bits.cpp)

# Normals from photos: shape from shading and its refinement, photometric stereo, lights and the
# intensity range, the bilateral filter, normal integration.
target_sources(crease_nodes PRIVATE
  normals/bilateral_normals.cpp
  normals/integrability.cpp
  normals/intensity_range.cpp
  normals/light_direction.cpp
  normals/light_estimation.cpp
  normals/normal_integration.cpp
  normals/photometric_stereo.cpp
  normals/pixel_domain.cpp
  normals/shape_from_shading.cpp
  normals/shape_from_shading_avx2.cpp
  normals/shape_from_shading_avx512.cpp
  normals/prior_refinement.cpp
  normals/shape_from_shading_refinement.cpp
  normals/silhouette_normals.cpp
  normals/sparse_spd_solve.cpp
  normals/sphere_quadratic.cpp)
# The AVX-512 copy of the shape-from-shading kernel; shape_from_shading_avx2.cpp runs it only on
# CPUs that have x86-64-v4, and it gives the same bits as the AVX2 one
# (nodes/normals/shape_from_shading_formula.h). Its instruction set is not the precompiled
# header's.
set_source_files_properties(normals/shape_from_shading_avx512.cpp
                            PROPERTIES COMPILE_OPTIONS -march=x86-64-v4 SKIP_PRECOMPILE_HEADERS ON)

# Detail maps: difference, apply, blend.
target_sources(crease_nodes PRIVATE
  detail/apply_detail.cpp
  detail/blend_detail.cpp
  detail/normal_difference.cpp)

# Capture geometry: cameras, markers (detection, naming, scores), rigid alignment, triangulation.
target_sources(crease_nodes PRIVATE
  capture/blob_detection.cpp
  capture/camera.cpp
  capture/marker_naming.cpp
  capture/marker_score.cpp
  capture/markers.cpp
  capture/rigid_alignment.cpp
  capture/triangulation.cpp)

# The expression space: the weights' QP, stabilization, sequences.
target_sources(crease_nodes PRIVATE
  expression/expression_weights.cpp
  expression/simplex_qp.cpp
  expression/weight_sequence.cpp)

# Meshes and UV space: shading fields, tangent frames, fitting, baking, rasterization, padding.
target_sources(crease_nodes PRIVATE
  mesh/bake.cpp
  mesh/depth_buffer.cpp
  mesh/depth_map.cpp
  mesh/face_fit.cpp
  mesh/fan_triangles.cpp
  mesh/mesh.cpp
  mesh/mesh_shading.cpp
  mesh/tangent_frame.cpp
  mesh/thin_plate_spline.cpp
  mesh/triangle_raster.cpp
  mesh/uv_padding.cpp)
