// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/normal_channels.h"

#include <string>
#include <vector>

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/image/normal_encoding.h"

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
  return NormalEncoding{channel, sign, packed}.is_native();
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
  Image out(stored.bounds(), 4);
  decode_normals(out, stored, stored.bounds(), {channel, sign, packed});
  return out;
}

ConstImageView NormalChannels::native(const ConstImageView& stored, Image& storage) const {
  if (is_native() || stored.empty()) return stored;
  storage = decode(stored);
  return storage.view();
}

void NormalChannels::encode(const ImageView& normals, const Rect& region) const {
  encode_normals(normals, region, {channel, sign, packed});
}

}  // namespace crease::ofx
