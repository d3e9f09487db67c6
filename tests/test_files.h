// SPDX-License-Identifier: Apache-2.0
#pragma once

// Writing the small input files tests hand to Crease.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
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

/// A file's bytes, and a file of `bytes`: for tests that rewrite what a writer wrote.
inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

/// Rewrites an EXR's dataWindow and displayWindow attributes (box2i: xmin, ymin, xmax, ymax, as
/// little-endian int32 after the name, the type name and a 4-byte size; OpenEXR file layout) so
/// that the header claims a width of `width` over the same rows: a header bomb whose own offset
/// table is intact, so OpenEXR opens it.
inline void claim_exr_width(const std::filesystem::path& path, int width) {
  std::string bytes = read_bytes(path);
  for (const std::string name : {"dataWindow", "displayWindow"}) {
    const std::string key = name + std::string(1, '\0') + "box2i" + std::string(1, '\0');
    const std::size_t at = bytes.find(key);
    if (at == std::string::npos) throw std::runtime_error(path.string() + " has no " + name);
    const std::int32_t xmax = width - 1;
    std::memcpy(&bytes[at + key.size() + 4 + 8], &xmax, 4);
  }
  write_bytes(path, bytes);
}

/// Writes `mesh` as an OBJ (io/mesh_file.h).
inline std::filesystem::path write_mesh(const std::filesystem::path& path, const Mesh& mesh) {
  AtomicOutput out(path, {});
  write_mesh_file(out, mesh);
  return path;
}

}  // namespace crease::test
