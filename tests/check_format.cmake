# SPDX-License-Identifier: Apache-2.0
# Fails listing the C++ files that clang-format would change.
# Every C++ file of the tree, whatever folder a new module takes; build folders inside the source
# tree (build/, build-asan/) hold CMake's generated sources and are not Crease's.
file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/*.h ${SOURCE_DIR}/*.cpp)
list(FILTER sources EXCLUDE REGEX "^(build[^/]*|\\.git)/")
set(unformatted "")
foreach(f IN LISTS sources)
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${f}
                  WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    list(APPEND unformatted ${f})
  endif()
endforeach()
list(LENGTH sources count)
if(unformatted)
  message(FATAL_ERROR "not formatted (run clang-format -i): ${unformatted}")
endif()
message(STATUS "${count} files formatted as .clang-format says")
