// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>

namespace crease {

/// Checks what an OpenEXR file's headers claim against the file's size, before OpenEXR reads
/// them. OpenEXR allocates what a header claims before it finds the file too short for it: an
/// attribute's value (its 32-bit size), a preview's pixels (width × height × 4 bytes) and the
/// chunk offset table (8 bytes a chunk, from the data window, the compression and the tiles),
/// so a 1 KB file can cost gigabytes before the read fails.
///
/// Refused, each a BadInput Error naming `path` and the claim:
///  - an attribute whose size is negative or larger than the bytes left in the file;
///  - an attribute name or type longer than the format allows (31 bytes, 255 with the
///    long-names flag) or not ended before the file;
///  - a preview whose size is not 8 + 4 × width × height;
///  - offset tables (every part's, level 0 of a tiled part: a lower bound) larger than the
///    bytes after the headers;
///  - tiles of more pixels than both their part's data window and 4096 × 4096 (a reader holds
///    a whole tile: such a tile costs memory for padding alone).
/// A file that does not begin with OpenEXR's magic number is not looked at (its own reader
/// checks it). Reads the headers' names and sizes and seeks past the values: memory is
/// constant whatever the file claims.
void check_exr_structure(const std::filesystem::path& path);

}  // namespace crease
