# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(Crease VERSION 0.1.0 DESCRIPTION "Fine facial detail from photos, and relighting" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The OFX bundle is a shared object that links the same static module libraries as the CLI.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(CREASE_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(CREASE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CREASE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CREASE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(CREASE_FUZZ "Build the libFuzzer targets too (clang; with CREASE_SANITIZE)" OFF)
# The sanitizer build leaves the Python package out: an extension module under ASan needs the
# sanitizer runtime preloaded into the interpreter.
if(CREASE_SANITIZE)
  set(_python_default OFF)
else()
  set(_python_default ON)
endif()
option(CREASE_PYTHON "Build the crease Python package (pybind11)" ${_python_default})
# One fixed instruction set for every build, so that farm machines produce the same pixels:
# -march=native would let each machine pick its own vector width and FMA contractions.
set(CREASE_ARCH "x86-64-v3" CACHE STRING "Target instruction set (-march); the same on every farm machine")

include(CreaseCompilerFlags)
include(CreaseDependencies)

add_subdirectory(nodes)
add_subdirectory(io)
add_subdirectory(method)
add_subdirectory(evaluation)
add_subdirectory(renderer)
add_subdirectory(lookdev)
add_subdirectory(pipeline)
add_subdirectory(sample)
add_subdirectory(cli)
add_subdirectory(plugin)
if(CREASE_PYTHON)
  add_subdirectory(python)
endif()

install(DIRECTORY ocio_config/ DESTINATION share/crease/ocio_config)

if(CREASE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CREASE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CREASE_FUZZ AND NOT CREASE_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
