// SPDX-License-Identifier: Apache-2.0
#include "method/normal_denoise.h"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {

BilateralNormalsOptions checked_denoise(const BilateralNormalsOptions& d, const std::string& what) {
  if (!(d.spatial_sigma > 0) || !(d.spatial_sigma <= kMaxBilateralRadius) ||
      !(d.range_sigma_deg >= 0) || !std::isfinite(d.range_sigma_deg))
    throw_bad_input(
        fmt::format("{}: expected SPATIAL[,RANGE] (spatial sigma in pixels, range "
                    "sigma in degrees) with positive sigmas, the spatial one at most {}",
                    what, kMaxBilateralRadius));
  return d;
}

void denoise_normals(Image& normals, const BilateralNormalsOptions& d) {
  Image filtered(normals.bounds(), 4);
  bilateral_normals(filtered, normals, normals.bounds(), d);
  normals = std::move(filtered);
}

}  // namespace crease
