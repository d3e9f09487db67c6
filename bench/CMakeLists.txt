# SPDX-License-Identifier: Apache-2.0

# The expression space: one QP solve (Google Benchmark) and the leave-one-out table (plain
# program, on the synthetic face the tests use).
add_executable(bench_qp bench_qp.cpp)
target_link_libraries(bench_qp PRIVATE crease_nodes benchmark::benchmark crease::options)
add_executable(bench_leave_one_out bench_leave_one_out.cpp ../tests/synthetic_expressions.cpp)
target_link_libraries(bench_leave_one_out PRIVATE crease_nodes crease::options)
add_executable(bench_weight_flicker bench_weight_flicker.cpp ../tests/synthetic_expressions.cpp)
target_link_libraries(bench_weight_flicker PRIVATE crease_nodes crease::options)
