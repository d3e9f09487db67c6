# SPDX-License-Identifier: Apache-2.0
# `cmake --install` lays the bundle out as hosts expect it, and a host finds and runs it through
# OFX_PLUGIN_PATH: installs into PREFIX, checks the layout, runs the bundle tests against the
# installed copy. Arguments: BUILD_DIR, PREFIX, HOST_TEST (the plugin_host_test program).
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
                RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${status}")
endif()
set(bundle "${PREFIX}/OFX/Plugins/Crease.ofx.bundle/Contents")
foreach(file "${bundle}/Linux-x86-64/Crease.ofx" "${bundle}/Resources/ocio_config/config.ocio")
  if(NOT EXISTS "${file}")
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
execute_process(
  COMMAND "${CMAKE_COMMAND}" -E env "OFX_PLUGIN_PATH=/nonexistent:${PREFIX}/OFX/Plugins"
          "${HOST_TEST}" --gtest_brief=1
  RESULT_VARIABLE status)
file(REMOVE_RECURSE "${PREFIX}")
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the installed bundle failed the host tests")
endif()
