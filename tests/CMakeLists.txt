# SPDX-License-Identifier: Apache-2.0
# One ctest entry per test program: programs linked to OpenImageIO take ~0.5 s just to start,
# so the suite does not spawn one process per test case.
function(crease_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} crease_evaluation GTest::gtest_main GTest::gmock
                        crease::options)
  target_compile_definitions(${name} PRIVATE
    CREASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CREASE_EXE="$<TARGET_FILE:crease>")
  # A test program's own code is assertions, fixtures and small loops; the code under test is in
  # the libraries and keeps the build's optimisation. -O1 compiles the tests about a quarter
  # faster than -O3 (GCC, nodes_expression_space_test.cpp: 38 s against 28 s).
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O1>)
  # One precompiled header for every test program: the first one's, reused by the others, whose
  # flags are its own plus their libraries' (CMAKE_DISABLE_PRECOMPILE_HEADERS=ON turns it off).
  get_property(pch GLOBAL PROPERTY CREASE_TEST_PCH)
  if(pch)
    target_precompile_headers(${name} REUSE_FROM ${pch})
  else()
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <Eigen/Geometry> <fmt/format.h>
                              <filesystem> <functional> <random> <string> <vector>)
    set_property(GLOBAL PROPERTY CREASE_TEST_PCH ${name})
  endif()
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
  set_tests_properties(${name} PROPERTIES TIMEOUT 600)
endfunction()

# Debian's python3 first: the lookdev report's browser test needs Debian's selenium and PIL
# (scripts/setup); the farm's tests read job files back with Python's shlex and XML parser.
find_program(CREASE_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(CREASE_SYSTEM_PYTHON3 python3 REQUIRED)

# Style is checked like any other property: every C++ file as .clang-format says.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME clang_format COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT}
           -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
endif()
# docs/cli.md names every subcommand and long option that `crease --help` lists.
add_test(NAME cli_docs COMMAND ${CMAKE_COMMAND} -DCREASE_EXE=$<TARGET_FILE:crease>
         -DDOC=${PROJECT_SOURCE_DIR}/docs/cli.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_docs.cmake)

# The include directions of docs/architecture.md hold for every file.
crease_test(architecture_test SOURCES architecture_test.cpp)

# The set-up both front ends share.
crease_test(method_test SOURCES method_test.cpp LIBS crease_method)

crease_test(nodes_image_view_test SOURCES nodes_image_view_test.cpp LIBS crease_nodes)
crease_test(nodes_image_difference_test SOURCES nodes_image_difference_test.cpp LIBS crease_nodes)
crease_test(nodes_heat_map_test SOURCES nodes_heat_map_test.cpp LIBS crease_nodes)
crease_test(nodes_bitmap_text_test SOURCES nodes_bitmap_text_test.cpp LIBS crease_nodes)
crease_test(io_image_file_test SOURCES io_image_file_test.cpp LIBS crease_io)
crease_test(io_exr_structure_test SOURCES io_exr_structure_test.cpp LIBS crease_io)
crease_test(io_png_structure_test SOURCES io_png_structure_test.cpp LIBS crease_io)
crease_test(io_colour_test SOURCES io_colour_test.cpp LIBS crease_io)

# The shipped OCIO config must pass OpenColorIO's own validation.
find_program(CREASE_OCIOCHECK ociocheck REQUIRED)
add_test(NAME ocio_config_valid
  COMMAND ${CREASE_OCIOCHECK} --iconfig ${PROJECT_SOURCE_DIR}/ocio_config/config.ocio)

# The `crease` program as users and scripts see it (runs the built binary).
crease_test(cli_test SOURCES cli_test.cpp LIBS crease_program crease_io nlohmann_json::nlohmann_json)
add_dependencies(cli_test crease)

crease_test(nodes_photometric_stereo_test SOURCES nodes_photometric_stereo_test.cpp LIBS crease_nodes)
crease_test(io_light_file_test SOURCES io_light_file_test.cpp LIBS crease_io)
crease_test(nodes_shape_from_shading_test SOURCES nodes_shape_from_shading_test.cpp LIBS crease_nodes)
crease_test(cli_sfs_test SOURCES cli_sfs_test.cpp LIBS crease_program crease_io)
add_dependencies(cli_sfs_test crease)
# The expression space's maths (nodes only).
crease_test(nodes_expression_space_test
  SOURCES nodes_expression_space_test.cpp synthetic_expressions.cpp
  LIBS crease_nodes)


# Detail maps and the expression space's files.
crease_test(nodes_detail_test SOURCES nodes_detail_test.cpp LIBS crease_nodes)
crease_test(io_detail_files_test SOURCES io_detail_files_test.cpp LIBS crease_io)
crease_test(cli_detail_test SOURCES cli_detail_test.cpp LIBS crease_program crease_io nlohmann_json::nlohmann_json)
add_dependencies(cli_detail_test crease)

# Normal integration and shape-from-shading refinement.
crease_test(nodes_sfs_refinement_test SOURCES nodes_sfs_refinement_test.cpp LIBS crease_nodes)
crease_test(nodes_prior_refinement_test SOURCES nodes_prior_refinement_test.cpp LIBS crease_nodes)

# Markers to 3D: detection, naming, tracking, triangulation, cameras.
crease_test(nodes_marker_detection_test
  SOURCES nodes_marker_detection_test.cpp synthetic_markers.cpp LIBS crease_nodes)
crease_test(nodes_triangulation_test
  SOURCES nodes_triangulation_test.cpp synthetic_markers.cpp LIBS crease_nodes)
crease_test(io_camera_file_test SOURCES io_camera_file_test.cpp LIBS crease_io)
crease_test(cli_markers_test SOURCES cli_markers_test.cpp synthetic_markers.cpp
  LIBS crease_program crease_io nlohmann_json::nlohmann_json)
add_dependencies(cli_markers_test crease)
# Meshes, fitting and baking.
crease_test(nodes_mesh_test SOURCES nodes_mesh_test.cpp synthetic_meshes.cpp LIBS crease_nodes)
crease_test(nodes_face_fit_test SOURCES nodes_face_fit_test.cpp synthetic_meshes.cpp LIBS crease_nodes)
crease_test(nodes_bake_test SOURCES nodes_bake_test.cpp synthetic_meshes.cpp LIBS crease_nodes)
crease_test(io_mesh_file_test SOURCES io_mesh_file_test.cpp synthetic_meshes.cpp LIBS crease_io)
crease_test(cli_mesh_test SOURCES cli_mesh_test.cpp synthetic_meshes.cpp LIBS crease_program crease_io)
add_dependencies(cli_mesh_test crease)

# The renderer.
crease_test(renderer_subdivision_test SOURCES renderer_subdivision_test.cpp synthetic_meshes.cpp
            LIBS crease_renderer)
crease_test(renderer_integrator_test SOURCES renderer_integrator_test.cpp synthetic_meshes.cpp
            LIBS crease_renderer)
crease_test(cli_render_test SOURCES cli_render_test.cpp synthetic_meshes.cpp LIBS crease_program crease_renderer)
add_dependencies(cli_render_test crease)
crease_test(cli_lookdev_test SOURCES cli_lookdev_test.cpp synthetic_meshes.cpp LIBS crease_program crease_io)
add_dependencies(cli_lookdev_test crease)
crease_test(cli_relight_face_test SOURCES cli_relight_face_test.cpp LIBS crease_program crease_sample)
add_dependencies(cli_relight_face_test crease)
crease_test(renderer_lights_test SOURCES renderer_lights_test.cpp LIBS crease_renderer)
crease_test(renderer_sampling_test SOURCES renderer_sampling_test.cpp LIBS crease_renderer)

# Pipelines and the farm.
crease_test(pipeline_test SOURCES pipeline_test.cpp LIBS crease_program crease_pipeline)
# Hostile paths and names in every engine's job files, read back by Python's shlex and XML parser.
crease_test(pipeline_hostile_values_test SOURCES pipeline_hostile_values_test.cpp
            LIBS crease_program crease_pipeline)
target_compile_definitions(pipeline_hostile_values_test PRIVATE
                           CREASE_PYTHON3="${CREASE_SYSTEM_PYTHON3}")
crease_test(cli_run_test SOURCES cli_run_test.cpp ${PROJECT_SOURCE_DIR}/cli/runtime/termination.cpp
            LIBS crease_program crease_pipeline)
add_dependencies(cli_run_test crease)
# A one-node Slurm cluster runs a job array (tests/farm/slurm_test; it installs Slurm and munge
# from Debian when missing and it may). Not under the sanitizers: it tests Slurm's handling of
# the job, and the sanitized build's run and farm code is covered by the tests above. Alone,
# so that the cluster's two cores are its own.
if(NOT CREASE_SANITIZE)
  add_test(NAME farm_slurm_test
           COMMAND ${PROJECT_SOURCE_DIR}/tests/farm/slurm_test $<TARGET_FILE:crease>)
  set_tests_properties(farm_slurm_test PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
# The OpenFX bundle: a test host written here dlopens the built Crease.ofx and renders
# its nodes in every mode; the outputs are compared with the `crease` program's.
add_library(crease_ofx_test_host STATIC
  ofx_host/effect_suite.cpp
  ofx_host/host_image.cpp
  ofx_host/host_state.cpp
  ofx_host/message_suite.cpp
  ofx_host/param_store.cpp
  ofx_host/property_store.cpp
  ofx_host/test_host.cpp
  ofx_host/thread_suite.cpp)
target_link_libraries(crease_ofx_test_host PUBLIC crease_nodes crease::options Imath::Imath
                      Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(crease_ofx_test_host PRIVATE
  CREASE_OFX_BINARY="$<TARGET_FILE:crease_ofx>")
add_dependencies(crease_ofx_test_host crease_ofx)
crease_test(plugin_host_test SOURCES plugin_host_test.cpp plugin_test_support.cpp
            LIBS crease_ofx_test_host crease_program crease_io)
add_dependencies(plugin_host_test crease)
crease_test(plugin_detail_test SOURCES plugin_detail_test.cpp plugin_test_support.cpp
            LIBS crease_ofx_test_host crease_program crease_io)
add_dependencies(plugin_detail_test crease)
crease_test(plugin_sfs_test SOURCES plugin_sfs_test.cpp plugin_test_support.cpp
            LIBS crease_ofx_test_host crease_program crease_io)
add_dependencies(plugin_sfs_test crease)
crease_test(plugin_relight_test SOURCES plugin_relight_test.cpp plugin_test_support.cpp
            synthetic_meshes.cpp LIBS crease_ofx_test_host crease_program crease_io)
add_dependencies(plugin_relight_test crease)
# The descriptors as a host sees them: labels, contexts, pages and groups.
crease_test(plugin_descriptor_test SOURCES plugin_descriptor_test.cpp LIBS crease_ofx_test_host)
# docs/openfx.md: every effect's inputs and parameters as the bundle declares them.
crease_test(plugin_docs_test SOURCES plugin_docs_test.cpp LIBS crease_ofx_test_host)
add_test(NAME plugin_install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/plugin_install_prefix
          -DHOST_TEST=$<TARGET_FILE:plugin_host_test>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_bundle_test.cmake)
set_tests_properties(plugin_install PROPERTIES TIMEOUT 600)
# The sample capture and the demo.
crease_test(sample_capture_test SOURCES sample_capture_test.cpp LIBS crease_sample)
crease_test(io_atomic_directory_test SOURCES io_atomic_directory_test.cpp LIBS crease_io)
crease_test(nodes_contact_sheet_test SOURCES nodes_contact_sheet_test.cpp LIBS crease_nodes)
crease_test(cli_demo_test SOURCES cli_demo_test.cpp
            LIBS crease_program crease_io nlohmann_json::nlohmann_json)
add_dependencies(cli_demo_test crease)
# The Python package: pytest on the interpreter it was built for, each binding against the
# crease program's own output on the same files.
if(CREASE_PYTHON)
  foreach(_suite arrays images detail expression normals render run capture mesh install)
    add_test(NAME python_${_suite}_test
             COMMAND ${CREASE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${_suite}.py)
    set_tests_properties(python_${_suite}_test PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;CREASE_EXE=$<TARGET_FILE:crease>;CREASE_BUILD_DIR=${CMAKE_BINARY_DIR}")
  endforeach()
endif()

# The longest tests start first (CTest runs higher COST first when it has no timings of its own,
# as in a fresh build), so that the short ones share the other cores with them instead of
# leaving them to run alone at the end.
set_tests_properties(cli_demo_test PROPERTIES COST 1000)
set_tests_properties(nodes_sfs_refinement_test PROPERTIES COST 500)
# The lookdev HTML report: its baked display views, its data files, and the page in a browser.
crease_test(lookdev_report_test SOURCES lookdev_display_lut_test.cpp lookdev_report_data_test.cpp
            LIBS crease_lookdev crease_io ZLIB::ZLIB Imath::Imath nlohmann_json::nlohmann_json)
# The page in headless Chromium (selenium + chromedriver), against `crease convert`; skipped
# (77) when the browser, its driver, selenium, PIL or oiiotool are missing.
add_test(NAME lookdev_report_browser_test
         COMMAND ${CREASE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/lookdev_report_test.py
                 $<TARGET_FILE:crease>)
set_tests_properties(lookdev_report_browser_test PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
# Every parser's fuzz target, replaying its corpus.
add_subdirectory(fuzz)
