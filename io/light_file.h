// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <vector>

#include "nodes/normals/photometric_stereo.h"

namespace crease {

/// Reads a photometric-stereo lights file (docs/formats/lights.md; `crease sfs ... --lights FILE`):
/// one line per photo, in the photos' order, holding `x y z` (the direction toward the light,
/// camera space: x right, y up, z toward the camera) and optionally `r g b` (the light's linear
/// intensity; 1 1 1 when absent). Numbers are separated by whitespace or commas; `#` starts a
/// comment; blank lines are skipped. Directions are normalised.
///
/// Throws BadInput naming the file and line (`lights.txt:4: ...`) for a missing or unreadable
/// file, a non-numeric field, a count of numbers other than 3 or 6, a value that is not finite,
/// a zero direction, an intensity component that is not positive, or a file with no lights.
std::vector<PhotometricLight> read_light_file(const std::filesystem::path& path);

/// Sets each light's intensity from a file of one `r g b` line per light, in the same order and
/// syntax (DiLiGenT's light_intensities.txt keeps intensities apart from directions). Throws
/// BadInput naming the file and line for the same faults, and when the file's line count differs
/// from `lights.size()`.
void read_light_intensities(const std::filesystem::path& path,
                            std::vector<PhotometricLight>& lights);

}  // namespace crease
