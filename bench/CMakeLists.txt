# SPDX-License-Identifier: Apache-2.0
# Accuracy of the shape-from-shading refinement on the shared data (a plain program).
add_executable(bench_sfs_refinement bench_sfs_refinement.cpp)
target_link_libraries(bench_sfs_refinement PRIVATE crease_io crease_nodes crease::options)
target_compile_definitions(bench_sfs_refinement PRIVATE CREASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
