# SPDX-License-Identifier: Apache-2.0

# Photometric stereo: accuracy on DiLiGenT ball (a plain program) and speed (Google Benchmark).
add_executable(bench_ps_accuracy bench_ps_accuracy.cpp)
target_link_libraries(bench_ps_accuracy PRIVATE crease_io crease::options)
target_compile_definitions(bench_ps_accuracy PRIVATE CREASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_ps_speed bench_ps_speed.cpp)
target_link_libraries(bench_ps_speed PRIVATE crease_nodes benchmark::benchmark crease::options)
