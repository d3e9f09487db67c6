# SPDX-License-Identifier: Apache-2.0
# Compiler options shared by every Crease target, carried by the interface target crease::options.
add_library(crease_options INTERFACE)
add_library(crease::options ALIAS crease_options)

target_compile_options(crease_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-align
  -march=${CREASE_ARCH}
  # Contracting a*b+c into an FMA changes rounding; keep every expression as written so the same
  # source gives the same bits in Debug, Release and on every machine.
  -ffp-contract=off
  # These two change no value: they free the compiler from setting errno after sqrt and from
  # keeping floating-point exception flags exact, neither of which Crease reads. Without them GCC
  # vectorises no loop with a square root, nor one that selects between (possibly trapping)
  # computed values: the branch-free pixel loops in nodes/.
  -fno-math-errno -fno-trapping-math)
# GCC 12 reports false -Wmaybe-uninitialized inside Eigen's vectorised kernels.
target_compile_options(crease_options INTERFACE -Wno-maybe-uninitialized)

if(CREASE_WERROR)
  target_compile_options(crease_options INTERFACE -Werror)
endif()

# The sanitizer build: AddressSanitizer and UBSan, with the debug assertions on (-UNDEBUG over
# the build type's -DNDEBUG) but not Eigen's own (EIGEN_NO_DEBUG: a check on every coefficient
# access inside its sparse factorisations, which the suite runs for minutes), and line tables
# only for debug information (all a report's stack needs). CREASE_FUZZ adds libFuzzer's coverage
# instrumentation to every target, so the same build holds the test suite and the fuzz targets.
if(CREASE_FUZZ AND NOT CREASE_SANITIZE)
  message(FATAL_ERROR "CREASE_FUZZ is part of the sanitizer build: add -DCREASE_SANITIZE=ON")
endif()
if(CREASE_SANITIZE)
  target_compile_options(crease_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
    -UNDEBUG -DEIGEN_NO_DEBUG)
  target_link_options(crease_options INTERFACE -fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    target_compile_options(crease_options INTERFACE -gline-tables-only)
  else()
    target_compile_options(crease_options INTERFACE -g1)
  endif()
endif()
if(CREASE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CREASE_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  target_compile_options(crease_options INTERFACE -Wno-unknown-warning-option)
endif()

# libFuzzer's coverage instrumentation (with CREASE_FUZZ) on the code that parses files: the
# targets and source files named. Not on everything: it calls back on every comparison, and
# the sanitizer suite's numeric code ran three times slower with it (nodes_sfs_refinement_test
# 253 s, 81 s without), while the fuzz targets need coverage only where input bytes decide.
#   crease_fuzz_coverage(TARGETS t... SOURCES f...)
function(crease_fuzz_coverage)
  if(NOT CREASE_FUZZ)
    return()
  endif()
  cmake_parse_arguments(arg "" "" "TARGETS;SOURCES" ${ARGN})
  foreach(target IN LISTS arg_TARGETS)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  if(arg_SOURCES)
    set_property(SOURCE ${arg_SOURCES} APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
  endif()
endfunction()
target_include_directories(crease_options INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(crease_options INTERFACE
  CREASE_VERSION="${PROJECT_VERSION}")
