# SPDX-License-Identifier: Apache-2.0
# Fails listing the C++ files that clang-format would change.
file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR}
  ${SOURCE_DIR}/nodes/*.h ${SOURCE_DIR}/nodes/*.cpp ${SOURCE_DIR}/io/*.h ${SOURCE_DIR}/io/*.cpp
  ${SOURCE_DIR}/renderer/*.h ${SOURCE_DIR}/renderer/*.cpp ${SOURCE_DIR}/plugin/*.h
  ${SOURCE_DIR}/plugin/*.cpp ${SOURCE_DIR}/cli/*.h ${SOURCE_DIR}/cli/*.cpp
  ${SOURCE_DIR}/tests/*.h ${SOURCE_DIR}/tests/*.cpp ${SOURCE_DIR}/bench/*.h ${SOURCE_DIR}/bench/*.cpp)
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
