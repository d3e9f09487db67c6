// SPDX-License-Identifier: Apache-2.0
#include "pipeline/frame_chunks.h"

#include <algorithm>
#include <cstdint>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {

std::size_t chunk_count(std::size_t frame_count, int chunk) {
  if (chunk <= 0)
    throw_bad_input(fmt::format("--chunk {}: a chunk holds one frame or more", chunk));
  return (frame_count + std::size_t(chunk) - 1) / std::size_t(chunk);
}

std::vector<int> chunk_frames(const std::vector<int>& frames, int chunk, long index) {
  const std::size_t count = chunk_count(frames.size(), chunk);
  if (index < 0 || std::size_t(index) >= count)
    throw_bad_input(fmt::format(
        "--task {}: the {} frames in chunks of {} make {} task{}, "
        "numbered 0 to {}",
        index, frames.size(), chunk, count, count == 1 ? "" : "s", count == 0 ? 0 : count - 1));
  const std::size_t begin = std::size_t(index) * std::size_t(chunk);
  const std::size_t end = std::min(frames.size(), begin + std::size_t(chunk));
  return {frames.begin() + std::ptrdiff_t(begin), frames.begin() + std::ptrdiff_t(end)};
}

std::vector<int> frames_between(const std::vector<int>& frames, int first, int last) {
  std::vector<int> chosen;
  for (int f : frames)
    if (f >= first && f <= last) chosen.push_back(f);
  if (chosen.empty())
    throw_bad_input(
        fmt::format("--first {} --last {}: no frame of the set lies there", first, last));
  return chosen;
}

std::string frame_set_text(const std::vector<int>& frames) {
  std::vector<std::string> items;
  std::size_t i = 0;
  while (i < frames.size()) {
    std::size_t j = i;  // the run frames[i..j] with one spacing
    if (i + 1 < frames.size()) {
      const std::int64_t step = std::int64_t(frames[i + 1]) - frames[i];
      j = i + 1;
      while (j + 1 < frames.size() && std::int64_t(frames[j + 1]) - frames[j] == step) ++j;
      if (step != 1 && j - i < 2) j = i;  // two frames far apart read better alone
    }
    if (j == i) {
      items.push_back(std::to_string(frames[i]));
    } else {
      const std::int64_t step = std::int64_t(frames[i + 1]) - frames[i];
      items.push_back(step == 1 ? fmt::format("{}-{}", frames[i], frames[j])
                                : fmt::format("{}-{}x{}", frames[i], frames[j], step));
    }
    i = j + 1;
  }
  return fmt::format("{}", fmt::join(items, ","));
}

}  // namespace crease
