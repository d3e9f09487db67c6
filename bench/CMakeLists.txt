# SPDX-License-Identifier: Apache-2.0

# Single-light shape from shading: accuracy on renders of real ground truth (a plain program).
add_executable(bench_sfs_accuracy bench_sfs_accuracy.cpp)
target_link_libraries(bench_sfs_accuracy PRIVATE crease_io crease_nodes fmt::fmt crease::options)
target_compile_definitions(bench_sfs_accuracy PRIVATE CREASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
