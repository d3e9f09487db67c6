# SPDX-License-Identifier: Apache-2.0
# Every third-party package Crease uses, all from Debian 12, with the work-arounds its packaging needs.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(OpenEXR 3.1 CONFIG REQUIRED)
find_package(embree 3.13 CONFIG REQUIRED)
find_package(OpenSubdiv 3.5 MODULE REQUIRED)

# Debian's OpenImageIO export lists /usr/include/opencv4, which only exists with OpenCV's headers;
# CMake's generate step fails on a non-existent interface include directory, so drop those.
find_package(OpenImageIO 2.4 CONFIG REQUIRED)
foreach(_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  foreach(_property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
    get_target_property(_dirs ${_target} ${_property})
    if(_dirs)
      set(_existing "")
      foreach(_dir IN LISTS _dirs)
        if(EXISTS "${_dir}")
          list(APPEND _existing "${_dir}")
        endif()
      endforeach()
      set_target_properties(${_target} PROPERTIES ${_property} "${_existing}")
    endif()
  endforeach()
endforeach()

# OpenColorIO's CMake config computes an include directory of /include; pkg-config is right.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CreaseOCIO REQUIRED IMPORTED_TARGET GLOBAL OpenColorIO>=2.1)
add_library(OpenColorIO::OpenColorIO ALIAS PkgConfig::CreaseOCIO)

if(CREASE_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(CREASE_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()
