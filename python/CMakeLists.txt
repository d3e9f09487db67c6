# SPDX-License-Identifier: Apache-2.0
# The crease Python package: the extension module crease._crease (pybind11; one small file of
# bindings per subject over the same libraries as the CLI) and the package around it
# (python/crease: __init__.py, the type stubs). The build tree's python/ folder is importable as
# it is (PYTHONPATH=build/python); `cmake --install` puts the package, with the OCIO config it
# finds beside itself, in CREASE_PYTHON_INSTALL_DIR.
# Debian's interpreter, the one its numpy, pytest and pybind11 serve, rather than whichever
# python3 comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(CREASE_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/crease CACHE INTERNAL "")
pybind11_add_module(crease_python MODULE NO_EXTRAS
  module.cpp
  errors.cpp
  image_arrays.cpp
  metadata.cpp
  python_values.cpp
  image_bindings.cpp
  detail_bindings.cpp
  normals_bindings.cpp
  expression_bindings.cpp
  render_bindings.cpp
  run_bindings.cpp
  capture_bindings.cpp
  mesh_bindings.cpp)
set_target_properties(crease_python PROPERTIES
  OUTPUT_NAME _crease
  LIBRARY_OUTPUT_DIRECTORY ${CREASE_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(crease_python PRIVATE
  crease_cli crease_method crease_renderer crease_io crease_nodes crease_options fmt::fmt nlohmann_json::nlohmann_json)

# The pure-Python files, copied beside the module so the build tree is the package.
set(_package_files __init__.py __init__.pyi py.typed)
foreach(_file IN LISTS _package_files)
  configure_file(crease/${_file} ${CREASE_PYTHON_PACKAGE_DIR}/${_file} COPYONLY)
endforeach()

set(CREASE_PYTHON_INSTALL_DIR "${Python3_SITEARCH}" CACHE PATH
    "Where cmake --install puts the crease package (default: the interpreter's site-packages)")
# The component "python" is the package alone: cmake --install build --component python (with
# DESTDIR to stage it elsewhere, as tests/python/test_install.py does).
install(TARGETS crease_python LIBRARY DESTINATION ${CREASE_PYTHON_INSTALL_DIR}/crease
        COMPONENT python)
list(TRANSFORM _package_files PREPEND crease/)
install(FILES ${_package_files} DESTINATION ${CREASE_PYTHON_INSTALL_DIR}/crease COMPONENT python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/ocio_config/
        DESTINATION ${CREASE_PYTHON_INSTALL_DIR}/crease/ocio_config COMPONENT python)
set(CREASE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")
