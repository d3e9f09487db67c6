# SPDX-License-Identifier: Apache-2.0
# Fuzz targets for every parser. With CREASE_FUZZ (clang): libFuzzer programs, which
# scripts/fuzz runs from corpus/TARGET. Otherwise: each target linked with replay_main.cpp.
# Either way a test replays each corpus (the seeds and every input a fuzzing run found).
# Each target and the libraries its parsers live in (scripts/fuzz runs every fuzz_*.cpp here).
set(fuzz_json_files_libs crease_io crease_pipeline)
set(fuzz_text_files_libs crease_io)
set(fuzz_frame_text_libs crease_io)
set(fuzz_image_files_libs crease_io)
set(fuzz_pipeline_steps_libs crease_cli)
set(fuzz_scene_files_libs crease_renderer)
set(CREASE_FUZZ_TARGETS fuzz_json_files fuzz_text_files fuzz_frame_text fuzz_image_files
                        fuzz_pipeline_steps fuzz_scene_files)
foreach(target IN LISTS CREASE_FUZZ_TARGETS)
  if(CREASE_FUZZ)
    add_executable(${target} ${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    set(program ${target})
    # -runs=0: run every input of the corpus once, then stop.
    set(replay ${program} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  else()
    set(program ${target}_replay)
    add_executable(${program} ${target}.cpp replay_main.cpp)
    set(replay ${program} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  endif()
  if(CREASE_BUILD_TESTS)
    add_test(NAME ${target}_corpus COMMAND ${replay})
  endif()
  target_link_libraries(${program} PRIVATE ${${target}_libs})
endforeach()
if(CREASE_FUZZ)
  add_custom_target(crease_fuzz_targets DEPENDS ${CREASE_FUZZ_TARGETS})
endif()
