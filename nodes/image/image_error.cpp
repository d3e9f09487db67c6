// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/image_error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "nodes/image/parallel.h"

namespace crease {
namespace {

struct Sums {
  double weight = 0;     // Σ w
  double error = 0;      // Σ w Σ_c (t_c − r_c)²
  double reference = 0;  // Σ w Σ_c r_c²
};

Sums weighted_sums(const ConstImageView& reference, const ConstImageView& test, const Rect& region,
                   const ConstImageView& mask, const char* operation) {
  require_covers(reference, region, operation, "reference");
  require_covers(test, region, operation, "test");
  if (reference.channels() < 3 || test.channels() < 3)
    throw_processing(std::string(operation) + ": the images need three channels (RGB)");
  if (region.empty()) throw_bad_input(std::string(operation) + ": the region is empty");
  const Rect inside = mask.empty() ? Rect{} : intersect(region, mask.bounds());
  std::vector<Sums> rows(std::size_t(region.height()));
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      Sums s;
      for (int x = region.x0; x < region.x1; ++x) {
        const double w = mask.empty()            ? 1.0
                         : inside.contains(x, y) ? std::clamp(double(mask.pixel(x, y)[0]), 0.0, 1.0)
                                                 : 0.0;
        const float* r = reference.pixel(x, y);
        const float* t = test.pixel(x, y);
        double e = 0, q = 0;
        for (int c = 0; c < 3; ++c) {
          const double d = double(t[c]) - double(r[c]);
          e += d * d;
          q += double(r[c]) * double(r[c]);
        }
        s.weight += w;
        s.error += w * e;
        s.reference += w * q;
      }
      rows[std::size_t(y - region.y0)] = s;
    }
  });
  Sums total;
  for (const Sums& s : rows) {
    total.weight += s.weight;
    total.error += s.error;
    total.reference += s.reference;
  }
  if (!(total.weight > 0))
    throw_bad_input(std::string(operation) + ": the mask selects no pixel of the region");
  return total;
}

}  // namespace

double mean_squared_error(const ConstImageView& reference, const ConstImageView& test,
                          const Rect& region, const ConstImageView& mask) {
  const Sums s = weighted_sums(reference, test, region, mask, "mean_squared_error");
  return s.error / (3.0 * s.weight);
}

double relative_rmse(const ConstImageView& reference, const ConstImageView& test,
                     const Rect& region, const ConstImageView& mask) {
  const Sums s = weighted_sums(reference, test, region, mask, "relative_rmse");
  if (s.reference == 0) return s.error == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  return std::sqrt(s.error / s.reference);
}

double psnr(const ConstImageView& reference, const ConstImageView& test, const Rect& region,
            const ConstImageView& mask, const PsnrOptions& options) {
  if (!(options.peak > 0) || !std::isfinite(options.peak))
    throw_bad_input("psnr: the peak must be a finite number > 0");
  const Sums s = weighted_sums(reference, test, region, mask, "psnr");
  const double mse = s.error / (3.0 * s.weight);
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(options.peak * options.peak / mse);
}

}  // namespace crease
