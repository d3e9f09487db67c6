// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "sample/camera_noise.h"

namespace crease::sample {

struct SampleCaptureOptions {
  int photo_size = 512;  ///< front, left and right photos are this many pixels square
  int uv_size = 256;     ///< the truth detail maps' UV layout (the demo bakes to the same)
  int samples = 32;      ///< samples per pixel of every photo
  /// The camera's noise and quantisation on every photo (sample/camera_noise.h).
  CameraNoise camera;
};

/// How many progress steps write_sample_capture() reports.
int sample_capture_steps();

/// Writes the sample capture (sample/capture_files.h names every file) into `folder`, which
/// must exist: the generic face mesh and its landmarks, the cameras, the calibrated light and
/// its calibration sphere, the marker layouts, and per expression (sample/expressions.h) front
/// photos under each of three lights (none for the held-out expression) and left and right
/// photos showing the green dot markers, all
/// rendered by Crease's path tracer (renderer/) from the subject's mesh with the expression's
/// true detail map, plus the truth the demo measures against. `command` is stamped into every
/// image. Calls `step` once per finished part (sample_capture_steps() times). Deterministic:
/// the same options give the same files.
void write_sample_capture(const std::filesystem::path& folder, const SampleCaptureOptions& options,
                          const std::string& command,
                          const std::function<void(const std::string&)>& step);

}  // namespace crease::sample
