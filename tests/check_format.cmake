# SPDX-License-Identifier: Apache-2.0
# Fails listing the C++ files that clang-format would change.
# Every folder of C++ sources: the modules of docs/architecture.md, the tests and the benchmarks.
set(globs "")
foreach(folder nodes evaluation io method renderer pipeline sample cli plugin tests bench)
  list(APPEND globs ${SOURCE_DIR}/${folder}/*.h ${SOURCE_DIR}/${folder}/*.cpp)
endforeach()
file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR} ${globs})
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
