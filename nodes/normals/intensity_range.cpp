// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/intensity_range.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "nodes/normals/light_direction.h"

namespace crease {
namespace {

bool inside(const ConstImageView& mask, int x, int y) {
  return mask.empty() || mask.pixel(x, y)[0] > 0.5f;
}

// The finite values of intensity / albedo inside the mask, in row order.
std::vector<float> masked_values(const ConstImageView& intensity, const ConstImageView& mask,
                                 const ConstImageView& albedo, const Rect& region,
                                 const char* operation) {
  require_covers(intensity, region, operation, "intensity");
  if (!mask.empty()) require_covers(mask, region, operation, "mask");
  if (!albedo.empty()) require_covers(albedo, region, operation, "albedo");
  std::vector<float> values;
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) {
      if (!inside(mask, x, y)) continue;
      const float a = albedo.empty() ? 1.0f : albedo.pixel(x, y)[0];
      const float v = intensity.pixel(x, y)[0] / a;
      if (a > 0 && std::isfinite(v)) values.push_back(v);
    }
  return values;
}

// The value of rank round(p/100 · (n − 1)): a value of the data, whatever order it came in.
float percentile(std::vector<float>& values, double p) {
  const double rank = std::round(std::clamp(p, 0.0, 100.0) / 100.0 * double(values.size() - 1));
  auto at = values.begin() + std::ptrdiff_t(rank);
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

}  // namespace

IntensityRange intensity_range(const ConstImageView& intensity, const ConstImageView& mask,
                               const Rect& region, const IntensityRangeOptions& options) {
  std::vector<float> values =
      masked_values(intensity, mask, options.albedo, region, "intensity_range");
  IntensityRange r{0.0f, 0.0f, std::int64_t(values.size())};
  if (values.empty()) return r;
  r.imin = percentile(values, options.low_percentile);
  r.imax = percentile(values, options.high_percentile);
  return r;
}

IntensityRange calibrate_sphere(const ConstImageView& intensity, const ConstImageView& mask,
                                const Rect& region, const Eigen::Vector3f& light) {
  const Eigen::Vector3d s = unit_light(light, "calibration sphere light").cast<double>();
  require_covers(intensity, region, "calibrate_sphere", "intensity");
  if (mask.empty()) throw_bad_input("calibration sphere: needs a mask of the sphere");
  require_covers(mask, region, "calibrate_sphere", "mask");

  double area = 0, sum_x = 0, sum_y = 0;
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x)
      if (inside(mask, x, y)) area += 1, sum_x += x, sum_y += y;
  if (area < 100)
    throw_bad_input(fmt::format(
        "calibration sphere: its mask holds {} pixels; a sphere needs at least 100", area));
  const double cx = sum_x / area, cy = sum_y / area, radius = std::sqrt(area / std::numbers::pi);

  // Normal equations of I = a + b·(N·S) over the lit inner pixels; stray mask pixels far outside
  // the disk mean the silhouette is not a whole sphere.
  double stray = 0, n = 0, sd = 0, sdd = 0, si = 0, sdi = 0;
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) {
      if (!inside(mask, x, y)) continue;
      const double u = (x - cx) / radius, v = (cy - y) / radius, rr = u * u + v * v;
      if (rr > 1.1 * 1.1) stray += 1;
      if (rr >= 0.95 * 0.95) continue;
      const double d = u * s.x() + v * s.y() + std::sqrt(1.0 - rr) * s.z();
      const double i = intensity.pixel(x, y)[0];
      if (d <= 0.05 || !std::isfinite(i)) continue;
      n += 1, sd += d, sdd += d * d, si += i, sdi += d * i;
    }
  if (stray > 0.02 * area)
    throw_bad_input(
        "calibration sphere: its mask is not a disk (the whole sphere, and only it, must be "
        "masked in)");
  const double det = n * sdd - sd * sd;
  if (n < 10 || !(det > 1e-9 * n * n))
    throw_bad_input("calibration sphere: too few lit pixels to fit its shading");
  const double b = (n * sdi - sd * si) / det, a = (si - b * sd) / n;
  if (!(b > 0))
    throw_bad_input("calibration sphere: it is not brighter toward the light (wrong light?)");
  return {float(a), float(a + b), std::int64_t(n)};
}

float calibrate_card(const ConstImageView& intensity, const ConstImageView& mask,
                     const Rect& region) {
  std::vector<float> values = masked_values(intensity, mask, {}, region, "calibrate_card");
  if (values.empty()) throw_bad_input("calibration card: no finite pixel inside its mask");
  return percentile(values, 50.0);
}

}  // namespace crease
