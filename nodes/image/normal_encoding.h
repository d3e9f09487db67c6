// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>

#include "nodes/image/image_view.h"

namespace crease {

/// How a normal map stores a normal in its RGB: which channel, with which sign, carries each of
/// Crease's axes (camera or tangent space, x, y, z), and whether the values are packed into 0–1
/// as n·0.5 + 0.5 (8- and 16-bit normal maps). The default is Crease's own convention: RGB = xyz,
/// signed. A is validity in every convention.
struct NormalEncoding {
  std::array<int, 3> channel{0, 1, 2};  ///< the RGB channel of x, y, z: a permutation of 0, 1, 2
  std::array<float, 3> sign{1, 1, 1};   ///< +1 or −1 per axis (−1 for y: a y-down, DirectX map)
  bool packed = false;

  bool is_native() const;
};

/// dst = the normals `src` stores in `encoding`, in Crease's convention, over `region`: 4
/// channels, A as stored (1 for an RGB source); packed ones are renormalised (their quantisation
/// leaves them off the unit sphere; a zero vector stays zero). dst may not be src. Throws
/// Processing unless the encoding's channels are a permutation.
void decode_normals(const ImageView& dst, const ConstImageView& src, const Rect& region,
                    const NormalEncoding& encoding);

/// Crease's normals in `normals` over `region` put into `encoding`, in place (A untouched).
void encode_normals(const ImageView& normals, const Rect& region, const NormalEncoding& encoding);

}  // namespace crease
