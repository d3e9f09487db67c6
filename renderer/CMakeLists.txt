# SPDX-License-Identifier: Apache-2.0
# The relighting renderer: scene description, OpenSubdiv refinement, the Embree scene,
# lights, materials, the path tracer and its AOVs. Reads files only in scene_file.cpp and
# scene_json.cpp (SCENE.json) and lookdev_file.cpp (LOOKDEV.json), and writes them only in
# render_output.cpp (the render's EXR), through io/; the integrator works on plain pixel views,
# as the OpenFX Relight effect calls it.
add_library(crease_renderer STATIC
  aov.cpp
  camera_rays.cpp
  primary_hits.cpp
  embree_scene.cpp
  integrator.cpp
  lights.cpp
  materials.cpp
  microfacet.cpp
  render_output.cpp
  render_scene.cpp
  sampling.cpp
  lookdev_file.cpp
  scene_file.cpp
  scene_json.cpp
  subdivision.cpp
  subdivision_level.cpp
  subsurface.cpp
  texture.cpp)
target_link_libraries(crease_renderer
  PUBLIC crease_io crease_nodes
  PRIVATE embree OpenSubdiv::osdCPU)
crease_fuzz_coverage(SOURCES lookdev_file.cpp scene_file.cpp scene_json.cpp)
