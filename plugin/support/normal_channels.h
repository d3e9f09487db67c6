// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>

#include "nodes/image/image.h"
#include "plugin/support/params.h"

namespace crease::ofx {

/// How a node's normal maps hold a normal in their RGB: which channel, with which sign, carries
/// each of Crease's axes (camera space: x right, y up, z toward the camera), and whether the
/// values are packed into 0–1 as n·0.5 + 0.5 (8- and 16-bit normal maps). One setting serves a
/// node's normal inputs and its normal output alike, so a node passes its maps through in their
/// own convention (e.g. y down, G = −y, for DirectX-style maps). A stays validity. OpenFX gives
/// a node RGBA only: a normal layer (Nuke's N, a multi-part EXR's) reaches it through the host's
/// own channel routing (Shuffle, Copy), and this setting then names the layer's channel order.
struct NormalChannels {
  std::array<int, 3> channel{0, 1, 2};  ///< the RGB channel of x, y, z: a permutation
  std::array<float, 3> sign{1, 1, 1};
  bool packed = false;

  /// Crease's own convention: RGB = xyz, signed.
  bool is_native() const;

  /// The parameters: normal_x, normal_y, normal_z (R, G, B, −R, −G, −B) and normal_packed.
  static void describe(const ParamDefiner& p);
  /// Throws BadInput unless the three axes take three different channels.
  static NormalChannels from(const ParamValues& p);

  /// `stored`'s normals in Crease's convention (4 channels over its bounds; A as stored, 1 for
  /// RGB); packed ones are renormalised (their quantisation leaves them off the unit sphere).
  Image decode(const ConstImageView& stored) const;
  /// `stored` itself when the convention is native, else its decode() kept in `storage`.
  ConstImageView native(const ConstImageView& stored, Image& storage) const;
  /// Crease's normals over `region` of `normals` into this convention, in place.
  void encode(const ImageView& normals, const Rect& region) const;
};

}  // namespace crease::ofx
