// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/triangle_raster.h"

namespace crease {

TriangleRaster::TriangleRaster(const std::vector<std::array<Eigen::Vector2d, 3>>& triangles,
                               const Rect& grid)
    : grid_(grid),
      setup_(triangles.size()),
      bins_(grid.empty() ? 0 : std::size_t((grid.height() + kBandRows - 1) / kBandRows)) {
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const std::array<Eigen::Vector2d, 3>& v = triangles[t];
    if (!v[0].allFinite() || !v[1].allFinite() || !v[2].allFinite()) continue;
    Setup& s = setup_[t];
    s.p0 = v[0];
    s.e1 = v[1] - v[0];
    s.e2 = v[2] - v[0];
    const double area = s.e1.x() * s.e2.y() - s.e1.y() * s.e2.x();
    if (!(std::abs(area) > 0)) continue;
    s.inverse_area = 1.0 / area;
    const Eigen::Vector2d lo = v[0].cwiseMin(v[1]).cwiseMin(v[2]);
    const Eigen::Vector2d hi = v[0].cwiseMax(v[1]).cwiseMax(v[2]);
    // Pixel i's centre i + 0.5 is in [lo, hi] for i in [ceil(lo − 0.5), floor(hi − 0.5)];
    // clamped in double, so that far-away vertices cannot overflow an int.
    auto column = [&](double c) { return int(std::clamp(c, double(grid.x0), double(grid.x1))); };
    auto row = [&](double r) { return int(std::clamp(r, double(grid.y0), double(grid.y1))); };
    s.x0 = column(std::ceil(lo.x() - 0.5));
    s.y0 = row(std::ceil(lo.y() - 0.5));
    s.x1 = column(std::floor(hi.x() - 0.5) + 1);
    s.y1 = row(std::floor(hi.y() - 0.5) + 1);
    if (s.x0 >= s.x1 || s.y0 >= s.y1) continue;
    for (int b = band_of(s.y0); b <= band_of(s.y1 - 1); ++b)
      bins_[std::size_t(b)].push_back(int(t));
  }
}

}  // namespace crease
