# SPDX-License-Identifier: Apache-2.0
# Fuzz targets for every parser. With CREASE_FUZZ (clang): libFuzzer programs, which
# scripts/fuzz runs for a bounded time each from corpus/TARGET. Otherwise: each target linked
# with replay_main.cpp, and a test that replays its corpus (the seeds and every input a fuzzing
# run found).
set(CREASE_FUZZ_TARGETS fuzz_json_files fuzz_text_files fuzz_frame_text fuzz_image_files)
foreach(target IN LISTS CREASE_FUZZ_TARGETS)
  if(CREASE_FUZZ)
    add_executable(${target} ${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    set(program ${target})
  else()
    set(program ${target}_replay)
    add_executable(${program} ${target}.cpp replay_main.cpp)
    add_test(NAME ${target}_corpus
             COMMAND ${program} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  endif()
  target_link_libraries(${program} PRIVATE crease_io crease_pipeline)
endforeach()
if(CREASE_FUZZ)
  add_custom_target(crease_fuzz_targets DEPENDS ${CREASE_FUZZ_TARGETS})
endif()
