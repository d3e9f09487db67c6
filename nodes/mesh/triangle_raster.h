// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "nodes/image/rect.h"

namespace crease {

/// Triangles rasterised at pixel centres: the core shared by the UV layout's rasteriser and the
/// camera's depth buffer. Coordinates are continuous pixel positions (x right, y down; pixel
/// (i, j) covers [i, i+1) × [j, j+1), its centre is (i + 0.5, j + 0.5)).
///
/// The triangles are binned once by bands of kBandRows rows. A band is rasterised on its own and
/// visits, for each pixel, the triangles covering its centre in increasing index order, so a
/// per-pixel rule ("the first triangle", "the nearest, then the first") gives the same answer for
/// any split into bands and any number of threads. A centre on an edge (within 1e-10 in
/// barycentric terms) is covered by both triangles sharing the edge: meshes rasterise without
/// cracks. Triangles with a non-finite vertex or no area are left out.
class TriangleRaster {
 public:
  static constexpr int kBandRows = 16;

  TriangleRaster(const std::vector<std::array<Eigen::Vector2d, 3>>& triangles, const Rect& grid);

  const Rect& grid() const { return grid_; }

  /// Calls `band(rows)` for every part of `region` (clipped to the grid) that lies in one band,
  /// in parallel (TBB). `rows` spans region's columns.
  template <class Band>
  void for_each_band(const Rect& region, Band&& band) const {
    const Rect r = intersect(region, grid_);
    if (r.empty()) return;
    const int first = band_of(r.y0), last = band_of(r.y1 - 1);
    tbb::parallel_for(
        tbb::blocked_range<int>(first, last + 1, 1), [&](const tbb::blocked_range<int>& bands) {
          for (int b = bands.begin(); b != bands.end(); ++b) {
            const int y0 = grid_.y0 + b * kBandRows;
            band(Rect{r.x0, std::max(y0, r.y0), r.x1, std::min(y0 + kBandRows, r.y1)});
          }
        });
  }

  /// Calls `cover(t, x, y, b)` for every pixel (x, y) of `rows` (inside one band, as
  /// for_each_band gives them) whose centre lies in triangle t, with b the centre's barycentric
  /// coordinates (weights of the triangle's vertices 0, 1, 2). Per pixel, triangles come in
  /// increasing t.
  template <class Cover>
  void rasterize(const Rect& rows, Cover&& cover) const {
    if (rows.empty()) return;
    for (int t : bins_[std::size_t(band_of(rows.y0))]) {
      const Setup& s = setup_[std::size_t(t)];
      const int x0 = std::max(rows.x0, s.x0), x1 = std::min(rows.x1, s.x1);
      const int y0 = std::max(rows.y0, s.y0), y1 = std::min(rows.y1, s.y1);
      for (int y = y0; y < y1; ++y) {
        const double qy = y + 0.5 - s.p0.y();
        for (int x = x0; x < x1; ++x) {
          const double qx = x + 0.5 - s.p0.x();
          const double b1 = (qx * s.e2.y() - qy * s.e2.x()) * s.inverse_area;
          const double b2 = (s.e1.x() * qy - s.e1.y() * qx) * s.inverse_area;
          const double b0 = 1.0 - b1 - b2;
          if (b0 >= -kEdge && b1 >= -kEdge && b2 >= -kEdge)
            cover(t, x, y, Eigen::Vector3d(b0, b1, b2));
        }
      }
    }
  }

 private:
  static constexpr double kEdge = 1e-10;

  struct Setup {
    Eigen::Vector2d p0, e1, e2;
    double inverse_area = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< pixels whose centres the bounding box holds
  };

  int band_of(int y) const { return (y - grid_.y0) / kBandRows; }

  Rect grid_;
  std::vector<Setup> setup_;
  std::vector<std::vector<int>> bins_;  ///< per band, the triangles touching it, increasing
};

}  // namespace crease
