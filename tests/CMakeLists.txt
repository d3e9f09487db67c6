# SPDX-License-Identifier: Apache-2.0
# One ctest entry per test program: programs linked to OpenImageIO take ~0.5 s just to start,
# so the suite does not spawn one process per test case.
function(crease_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock crease::options)
  target_compile_definitions(${name} PRIVATE
    CREASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CREASE_EXE="$<TARGET_FILE:crease>")
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
  set_tests_properties(${name} PROPERTIES TIMEOUT 600)
endfunction()

# Style is checked like any other property: every C++ file as .clang-format says.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME clang_format COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT}
           -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
endif()

# Normal integration and shape-from-shading refinement (issue 3, item 5).
crease_test(nodes_sfs_refinement_test SOURCES nodes_sfs_refinement_test.cpp LIBS crease_nodes)
