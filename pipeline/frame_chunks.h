// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace crease {

/// How a frame set is cut into farm tasks, the same for every engine: the frames in ascending
/// order (as parse_frame_set gives them), cut into consecutive chunks of `chunk` frames, the last
/// one shorter when the count is not a multiple. Chunk i holds frames[i*chunk, (i+1)*chunk).
std::size_t chunk_count(std::size_t frame_count, int chunk);

/// The frames of chunk `index` (counting from 0). Throws BadInput when `chunk` is not positive or
/// `index` is not a chunk of the set (the message says how many there are).
std::vector<int> chunk_frames(const std::vector<int>& frames, int chunk, long index);

/// The frames of the set from `first` to `last`, both included: the chunk of an engine that names
/// its tasks by their first and last frame (OpenCue's #FRAME_START#/#FRAME_END#, Deadline's
/// <STARTFRAME>/<ENDFRAME>). Since chunks are consecutive runs of the sorted set, this is exactly
/// the chunk however the set has gaps or steps. Throws BadInput when no frame of the set is there.
std::vector<int> frames_between(const std::vector<int>& frames, int first, int last);

/// `frames` (ascending, each once) as a short frame set that parse_frame_set reads back to the
/// same frames and that OpenCue and Deadline also read: runs of consecutive frames as `a-b`,
/// evenly spaced runs of three or more as `a-bxS`, other frames alone, joined by commas.
std::string frame_set_text(const std::vector<int>& frames);

}  // namespace crease
