// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>

namespace crease {

/// Checks a PNG file's chunk lengths against the file's size, before libpng reads them. libpng
/// allocates a chunk's whole claimed length (up to 2³¹ − 1 bytes) before it reads the chunk, so
/// a 359-byte file whose tEXt chunk claimed 2 GB cost `crease info` 2.1 GB of memory before the
/// read failed.
///
/// Refused, a BadInput Error naming `path`, the chunk and its place: a chunk whose length, with
/// its type and CRC, runs past the end of the file, and a length beyond the format's 2³¹ − 1.
/// A file that does not begin with PNG's signature is not looked at (its own reader checks it).
/// Reads each chunk's length and type and seeks past its data: memory is constant whatever the
/// file claims. (Compressed text and profiles, which inflate as libpng reads them, are bounded by
/// libpng's own limits, not here.)
void check_png_structure(const std::filesystem::path& path);

}  // namespace crease
