// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>

#include "nodes/image/image_view.h"

namespace crease {

struct MarkerScoreOptions {
  /// The marker's colour as its pixels read in the source's space (linear RGB, the working space
  /// for photos brought there). Only its chroma matters: it must not be grey.
  std::array<float, 3> colour{0.0f, 1.0f, 0.0f};
};

/// How much each pixel looks like the marker: the projection of its colour p onto the marker's
/// chroma d = m − mean(m)·(1, 1, 1),
///
///   dst(x, y, 0) = d·p / |d|²,
///
/// which is 1 on the marker's colour, 0 on any grey (d sums to zero, so a grey level adds
/// nothing) and negative on colours opposite the marker's hue (skin, for green or blue dots).
/// The score is linear in p, so on a pixel a dot covers by a fraction a it is
/// a·score(dot) + (1 − a)·score(background): the sub-pixel centroid of detect_blobs relies on this.
/// A non-finite colour channel gives a NaN score. src needs 3 or more channels (the first three
/// are R, G, B); dst has one channel (or more: only channel 0 is written).
/// Throws BadInput when the marker colour is grey or not finite.
void marker_score(const ImageView& dst, const ConstImageView& src, const Rect& region,
                  const MarkerScoreOptions& options);

}  // namespace crease
