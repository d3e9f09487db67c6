// SPDX-License-Identifier: Apache-2.0
#pragma once

// Writing the small input files tests hand to Crease.

#include <filesystem>
#include <fstream>
#include <string>

#include "io/atomic_output.h"
#include "io/image_file.h"
#include "io/mesh_file.h"
#include "nodes/image/image.h"
#include "nodes/mesh/mesh.h"

namespace crease::test {

/// Writes `text` to `path` as is, creating its folder.
inline std::filesystem::path write_text(const std::filesystem::path& path,
                                        const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// Writes four-channel `pixels` (R, G, B, A; data window = its bounds) as an EXR with the given
/// display window (default: the data window), creating its folder.
inline std::filesystem::path write_rgba_exr(const std::filesystem::path& path, const Image& pixels,
                                            const Rect& display_window = {}) {
  ImageHeader header;
  header.format = "openexr";
  header.display_window = display_window.empty() ? pixels.bounds() : display_window;
  header.channel_names = {"R", "G", "B", "A"};
  std::filesystem::create_directories(path.parent_path());
  AtomicOutput out(path, {});
  write_image(out, pixels, header, {});
  return path;
}

/// Writes `mesh` as an OBJ (io/mesh_file.h).
inline std::filesystem::path write_mesh(const std::filesystem::path& path, const Mesh& mesh) {
  AtomicOutput out(path, {});
  write_mesh_file(out, mesh);
  return path;
}

}  // namespace crease::test
