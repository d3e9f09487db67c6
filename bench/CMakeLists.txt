# SPDX-License-Identifier: Apache-2.0
# Google Benchmark programs, one per file; run them by hand (see README.md), not in ctest.
add_library(crease_bench_support STATIC roofline.cpp)
target_link_libraries(crease_bench_support PUBLIC benchmark::benchmark crease::options Threads::Threads)

function(crease_bench name)
  cmake_parse_arguments(B "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE crease_bench_support ${B_LIBS})
endfunction()

crease_bench(bench_copy_channels LIBS crease_nodes)
crease_bench(bench_convert LIBS crease_io)
target_compile_definitions(bench_convert PRIVATE CREASE_EXE="$<TARGET_FILE:crease>")
add_dependencies(bench_convert crease)

# Proves the benchmark program runs (one short pass); its numbers mean nothing.
if(CREASE_BUILD_TESTS)
  add_test(NAME bench_smoke COMMAND bench_copy_channels --benchmark_min_time=0.01)
  set_tests_properties(bench_smoke PROPERTIES TIMEOUT 300)
endif()
