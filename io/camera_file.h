// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>

#include "io/atomic_output.h"
#include "nodes/capture/camera.h"

namespace crease {

/// The two views of a stereo marker capture (docs/formats/cameras.md, "CAMS.json").
struct CameraPair {
  Camera left;
  Camera right;
};

/// Reads a camera JSON (docs/formats/cameras.md):
/// `{"width": W, "height": H, "K": [[3 numbers] x 3], "R": [[3 numbers] x 3], "t": [3 numbers]}`,
/// K in pixels (conventions in nodes/capture/camera.h), R and t world to camera. Throws BadInput
/// naming the file and the JSON path of the fault (a missing or misspelt key, a wrong shape, a
/// non-number) and, through validate_camera(), a singular K or a non-orthonormal R.
Camera read_camera_file(const std::filesystem::path& path);

/// Reads CAMS.json: `{"left": CAMERA, "right": CAMERA}`, each checked as read_camera_file() does.
CameraPair read_camera_pair_file(const std::filesystem::path& path);

/// Writes `camera` as a camera JSON through `out` and commits it; numbers are written so that
/// they read back to the same doubles.
void write_camera_file(AtomicOutput& out, const Camera& camera);

/// Writes `cameras` as CAMS.json through `out` and commits it, each camera as write_camera_file()
/// writes one.
void write_camera_pair_file(AtomicOutput& out, const CameraPair& cameras);

}  // namespace crease
