// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>

#include "nodes/image/image.h"

namespace crease::test {

/// Unit normals (RGBA, A = validity) over `window` that differ per `seed`, tilted up to ~52°
/// in every direction, with A = 0 on a sparse lattice of pixels: inputs for the detail-map tests.
inline Image wavy_normals(double seed, const Rect& window) {
  Image n(window, 4);
  for (int y = window.y0; y < window.y1; ++y)
    for (int x = window.x0; x < window.x1; ++x) {
      const double a = 0.9 * std::sin(0.13 * x + seed) * std::cos(0.07 * y - seed);
      const double b = 3 * std::sin(0.05 * (x - y) + seed);
      float* p = n.pixel(x, y);
      p[0] = float(std::sin(a) * std::cos(b));
      p[1] = float(std::sin(a) * std::sin(b));
      p[2] = float(std::cos(a));
      p[3] = (x * 7 + y * 3) % 29 == 0 ? 0.0f : 1.0f;
    }
  return n;
}

}  // namespace crease::test
