# SPDX-License-Identifier: Apache-2.0
# Benchmark programs, one per file; run them by hand (see README.md), not in ctest.
# bench_*_accuracy programs are plain programs that print a table; the others are Google Benchmark.
add_library(crease_bench_support STATIC roofline.cpp)
target_link_libraries(crease_bench_support PUBLIC benchmark::benchmark crease::options Threads::Threads)

function(crease_bench name)
  cmake_parse_arguments(B "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${name}.cpp ${B_SOURCES})
  target_link_libraries(${name} PRIVATE crease_bench_support ${B_LIBS} crease_evaluation)
  target_compile_definitions(${name} PRIVATE CREASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

crease_bench(bench_copy_channels LIBS crease_nodes)
crease_bench(bench_convert LIBS crease_io)
target_compile_definitions(bench_convert PRIVATE CREASE_EXE="$<TARGET_FILE:crease>")
add_dependencies(bench_convert crease)

# Photometric stereo: accuracy on DiLiGenT ball and speed.
crease_bench(bench_ps_speed LIBS crease_nodes)

# Single-light shape from shading: accuracy on renders of real ground truth.
crease_bench(bench_sfs_accuracy LIBS crease_io)
crease_bench(bench_sfs_speed LIBS crease_nodes)

# The expression space: one QP solve, the leave-one-out table and weight flicker against the
# temporal weight, on the synthetic face the tests use.
crease_bench(bench_qp LIBS crease_nodes)
crease_bench(bench_leave_one_out LIBS crease_nodes SOURCES ../tests/synthetic_expressions.cpp)
crease_bench(bench_weight_flicker LIBS crease_nodes SOURCES ../tests/synthetic_expressions.cpp)

# Detail maps: blend against the memcpy roofline, difference and apply throughput.
crease_bench(bench_blend LIBS crease_nodes)

# Proves the benchmark program runs (one short pass); its numbers mean nothing.
if(CREASE_BUILD_TESTS)
  add_test(NAME bench_smoke COMMAND bench_copy_channels --benchmark_min_time=0.01)
  set_tests_properties(bench_smoke PROPERTIES TIMEOUT 300)
endif()

# Accuracy of the shape-from-shading refinement on the shared data.
crease_bench(bench_sfs_refinement LIBS crease_io)

# Markers to 3D: triangulation error against pixel noise, detection error on rendered
# dots (a plain program that prints two tables).
crease_bench(bench_triangulate LIBS crease_nodes SOURCES ../tests/synthetic_markers.cpp)
# Meshes: bake and un-bake on the generated face patch, error and throughput.
crease_bench(bench_bake LIBS crease_nodes SOURCES ../tests/synthetic_meshes.cpp)

# The renderer: ray rates, path-tracing and preview speed on a ~1M-triangle face.
crease_bench(bench_render LIBS crease_renderer embree SOURCES raw_embree.cpp ../tests/synthetic_meshes.cpp)

# Lookdev: 3 lights x 3 variants at 960 x 540 with --preview, the geometry built once.
crease_bench(bench_lookdev LIBS crease_lookdev crease_sample)
