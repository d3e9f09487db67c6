# SPDX-License-Identifier: Apache-2.0
# The OpenFX bundle: Crease.ofx.bundle/Contents/Linux-x86-64/Crease.ofx, a shared object holding
# the ABI declarations (abi/), the support layer (support/) and one small file per effect
# (effects/) over the same libraries as the CLI.
add_library(crease_ofx MODULE
  entry.cpp
  support/clip.cpp
  support/effect.cpp
  support/denoise_params.cpp
  support/effect_definition.cpp
  support/effect_support.cpp
  support/host.cpp
  support/host_threads.cpp
  support/normal_channels.cpp
  support/params.cpp
  support/pixel_views.cpp
  support/properties.cpp
  effects/apply_detail_effect.cpp
  effects/detail_blend_effect.cpp
  effects/normal_difference_effect.cpp
  effects/photometric_stereo_effect.cpp
  effects/relight_effect.cpp
  effects/shape_from_shading_effect.cpp)
set(CREASE_OFX_BUNDLE_DIR ${CMAKE_BINARY_DIR}/Crease.ofx.bundle CACHE INTERNAL "")
set_target_properties(crease_ofx PROPERTIES
  OUTPUT_NAME Crease PREFIX "" SUFFIX ".ofx"
  LIBRARY_OUTPUT_DIRECTORY ${CREASE_OFX_BUNDLE_DIR}/Contents/Linux-x86-64
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(crease_ofx PRIVATE crease_method crease_renderer crease_io crease_nodes Imath::Imath fmt::fmt)
target_link_options(crease_ofx PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
# Every symbol resolved at link time; except under clang's sanitizers, whose runtime lives in the
# program that loads the bundle (the test host), not in a library the bundle could name.
if(NOT (CREASE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
  target_link_options(crease_ofx PRIVATE -Wl,--no-undefined)
endif()
set_property(TARGET crease_ofx APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)

# Install: NAME.ofx.bundle/Contents/Linux-x86-64/NAME.ofx, the OCIO config in Contents/Resources
# (io/colour.cpp finds it there). Hosts search OFX_PLUGIN_PATH, then /usr/OFX/Plugins: the bundle
# goes to CREASE_OFX_PLUGINS_DIR when set; else /usr/OFX/Plugins when the install prefix is
# CMake's default (/usr/local), or <prefix>/OFX/Plugins for `cmake --install build --prefix P`.
set(CREASE_OFX_PLUGINS_DIR "" CACHE PATH
    "Where `cmake --install` puts Crease.ofx.bundle (empty: see plugin/CMakeLists.txt)")
install(CODE "
  set(_plugins \"${CREASE_OFX_PLUGINS_DIR}\")
  if(NOT _plugins)
    if(CMAKE_INSTALL_PREFIX STREQUAL /usr/local)
      set(_plugins /usr/OFX/Plugins)
    else()
      set(_plugins \"\${CMAKE_INSTALL_PREFIX}/OFX/Plugins\")
    endif()
  endif()
  file(INSTALL \"$<TARGET_FILE:crease_ofx>\"
       DESTINATION \"\${_plugins}/Crease.ofx.bundle/Contents/Linux-x86-64\")
  file(INSTALL \"${PROJECT_SOURCE_DIR}/ocio_config/\"
       DESTINATION \"\${_plugins}/Crease.ofx.bundle/Contents/Resources/ocio_config\")
")
