// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/normal_channels.h"

#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease::ofx {
namespace {

// The parameters' table: one choice per axis, then whether the values are packed.
const std::vector<std::string> kChannelOptions{"R", "G", "B", "-R", "-G", "-B"};
const ChoiceParam kAxes[] = {
    {"normal_x", "Normal x",
     "The channel holding the normal's x (camera right) in normal inputs and outputs",
     kChannelOptions, 0},
    {"normal_y", "Normal y",
     "The channel holding the normal's y (camera up); -G for maps with y down (DirectX)",
     kChannelOptions, 1},
    {"normal_z", "Normal z", "The channel holding the normal's z (toward the camera)",
     kChannelOptions, 2}};
const BoolParam kPacked{
    "normal_packed", "Normals packed 0-1",
    "Normal inputs and outputs hold n*0.5 + 0.5 (as 8- and 16-bit normal maps do)", false};

}  // namespace

bool NormalChannels::is_native() const {
  return channel == std::array<int, 3>{0, 1, 2} && sign == std::array<float, 3>{1, 1, 1} && !packed;
}

void NormalChannels::describe(const ParamDefiner& p) {
  for (const ChoiceParam& axis : kAxes) p.add(axis);
  p.add(kPacked);
}

NormalChannels NormalChannels::from(const ParamValues& p) {
  NormalChannels n;
  for (int axis = 0; axis < 3; ++axis) {
    const int choice = p.get(kAxes[axis]);
    n.channel[std::size_t(axis)] = choice % 3;
    n.sign[std::size_t(axis)] = choice < 3 ? 1.0f : -1.0f;
  }
  if (n.channel[0] == n.channel[1] || n.channel[0] == n.channel[2] || n.channel[1] == n.channel[2])
    throw_bad_input(
        "normal x, y and z: each must come from a different channel (R, G, B in some order)");
  n.packed = p.get(kPacked);
  return n;
}

Image NormalChannels::decode(const ConstImageView& stored) const {
  const Rect& b = stored.bounds();
  Image out(b, 4);
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) {
      const float* s = stored.pixel(x, y);
      float* d = out.pixel(x, y);
      for (std::size_t axis = 0; axis < 3; ++axis) {
        const float v = s[channel[axis]];
        d[axis] = sign[axis] * (packed ? 2 * v - 1 : v);
      }
      if (packed) {
        const float length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (length > 0)
          for (int k = 0; k < 3; ++k) d[k] /= length;
      }
      d[3] = stored.channels() > 3 ? s[3] : 1.0f;
    }
  return out;
}

ConstImageView NormalChannels::native(const ConstImageView& stored, Image& storage) const {
  if (is_native() || stored.empty()) return stored;
  storage = decode(stored);
  return storage.view();
}

void NormalChannels::encode(const ImageView& normals, const Rect& region) const {
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) {
      float* p = normals.pixel(x, y);
      float stored[3];
      for (std::size_t axis = 0; axis < 3; ++axis) {
        const float v = sign[axis] * p[axis];
        stored[channel[axis]] = packed ? v * 0.5f + 0.5f : v;
      }
      for (int k = 0; k < 3; ++k) p[k] = stored[k];
    }
}

}  // namespace crease::ofx
