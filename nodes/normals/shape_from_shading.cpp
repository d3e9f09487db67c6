// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/shape_from_shading.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>

#include <fmt/format.h>

#include "nodes/image/gradient_stream.h"
#include "nodes/normals/light_direction.h"
#include "nodes/normals/shape_from_shading_formula.h"

namespace crease {
namespace {

bool finite(float v) {
  return std::abs(v) <= std::numeric_limits<float>::max();
}

// Channel 0 of the gradient's rows: the intensity divided by the albedo, or Imin where the pixel
// carries no subject (masked out, not finite, albedo not positive). With an albedo, channel 1:
// 1 where the pixel gets a normal, also not in shadow (I/albedo ≤ Imin) or clipped
// (I ≥ saturation); else 0. Without one that is Imin < channel 0 < saturation, which the kernel
// tests itself (SfsFormula::lit_from_shading): one row fewer to write and read.
// Strides in floats; kPacked: all are 1, which makes the loads vector loads.
template <bool kMask, bool kAlbedo, bool kPacked>
void shade_row(const SfsFormula& formula, const float* intensity, std::ptrdiff_t intensity_stride,
               const float* mask, std::ptrdiff_t mask_stride, const float* albedo,
               std::ptrdiff_t albedo_stride, int width, float* shading, float* lit) {
  const SfsFormula f = formula;  // a copy, which the stores cannot alias: held in registers
  const std::ptrdiff_t is = kPacked ? 1 : intensity_stride, ms = kPacked ? 1 : mask_stride,
                       as = kPacked ? 1 : albedo_stride;
  for (int x = 0; x < width; ++x) {
    const float i = intensity[x * is];
    const float a = kAlbedo ? albedo[x * as] : 1.0f;
    const float s = kAlbedo ? i / a : i;
    const bool inside = !kMask || mask[x * ms] > 0.5f;
    // Bitwise on ints, not && on bools: no branch per pixel, so the loop vectorises.
    const int usable = int(inside) & int(finite(i)) & int(a > 0) & int(finite(s));
    shading[x] = usable ? s : f.imin;
    if (kAlbedo) lit[x] = (usable & int(i < f.saturation) & int(s > f.imin)) ? 1.0f : 0.0f;
  }
}

}  // namespace

int shape_from_shading_footprint(const ShapeFromShadingOptions& options) {
  return image_gradient_footprint(options.gradient);
}

void shape_from_shading(const ImageView& normals, const ConstImageView& intensity,
                        const ConstImageView& mask, const Rect& region,
                        const ShapeFromShadingOptions& options) {
  const Eigen::Vector3f s = unit_light(options.light, "shape_from_shading light");
  if (!(s.z() > 0))
    throw_bad_input(fmt::format(
        "shape_from_shading light: ({}, {}, {}) is behind the subject (z ≤ 0); a single-light "
        "photo needs the light on the camera's side",
        s.x(), s.y(), s.z()));
  if (!std::isfinite(options.imin) || !std::isfinite(options.imax) ||
      !(options.imax > options.imin))
    throw_bad_input(fmt::format("shape_from_shading: Imax ({}) must exceed Imin ({})", options.imax,
                                options.imin));
  require_valid(options.gradient, "shape_from_shading");
  require_covers(normals, region, "shape_from_shading", "normals");
  require_covers(intensity, region, "shape_from_shading", "intensity");
  if (normals.channels() < 4)
    throw_processing("shape_from_shading: the normal map needs four channels");
  if (region.empty()) return;

  // Everything the gradient reads, within the intensity's bounds (where it is clamped).
  const Rect read =
      intersect(region.padded(shape_from_shading_footprint(options)), intensity.bounds());
  const ConstImageView& albedo = options.albedo;
  if (!mask.empty()) require_covers(mask, read, "shape_from_shading", "mask");
  if (!albedo.empty()) require_covers(albedo, read, "shape_from_shading", "albedo");

  SfsFormula f{};
  f.imin = options.imin;
  const float range = options.imax - options.imin;
  f.inverse_range = 1.0f / range;
  f.saturation = options.saturation;
  f.lit_from_shading = albedo.empty();
  f.sx = s.x(), f.sy = s.y(), f.sz = s.z();
  const Eigen::Vector3f toward_view = Eigen::Vector3f(0, 0, 1) - s.z() * s;
  const bool has_prior = toward_view.norm() > 1e-6f;
  const Eigen::Vector3f prior =
      has_prior ? Eigen::Vector3f(toward_view.normalized()) : Eigen::Vector3f(1, 0, 0);
  f.flat_c_min = has_prior ? -std::numeric_limits<float>::infinity() : 1.0f;
  f.px = prior.x(), f.py = prior.y(), f.pz = prior.z();
  const double flat = double(options.flat_gradient) * range;
  f.flat_squared = options.flat_gradient > 0 ? float(flat * flat) : options.flat_gradient;

  // Strides in floats: a float view's strides are whole floats.
  const auto stride = [](const ConstImageView& v) {
    return v.pixel_stride() / std::ptrdiff_t(sizeof(float));
  };
  const std::ptrdiff_t out_stride = stride(normals);
  const SfsNormalRow normal_row = sfs_normal_row(sfs_fastest_isa());
  stream_gradient(
      options.gradient, intensity.bounds(), region, albedo.empty() ? 1 : 2,
      [&](int y, int x0, int x1, float* const* rows) {
        const float* i = intensity.pixel(x0, y);
        const float* m = mask.empty() ? nullptr : mask.pixel(x0, y);
        const float* a = albedo.empty() ? nullptr : albedo.pixel(x0, y);
        const std::ptrdiff_t is = stride(intensity), ms = m ? stride(mask) : 1,
                             as = a ? stride(albedo) : 1;
        const auto run = [&](auto with_mask, auto with_albedo) {
          if (is == 1 && ms == 1 && as == 1)
            shade_row<with_mask(), with_albedo(), true>(f, i, is, m, ms, a, as, x1 - x0, rows[0],
                                                        a ? rows[1] : nullptr);
          else
            shade_row<with_mask(), with_albedo(), false>(f, i, is, m, ms, a, as, x1 - x0, rows[0],
                                                         a ? rows[1] : nullptr);
        };
        using Yes = std::true_type;
        using No = std::false_type;
        if (m && a)
          run(Yes{}, Yes{});
        else if (m)
          run(Yes{}, No{});
        else if (a)
          run(No{}, Yes{});
        else
          run(No{}, No{});
      },
      [&](const GradientRow& row) {
        // The engine fills row y + footprint + 1 next (nodes/image/gradient_stream.h).
        const int next = row.y + shape_from_shading_footprint(options) + 1;
        SfsPrefetch prefetch{};
        const auto ahead = [&](const ConstImageView& v) {
          return !v.empty() && next < read.y1 && stride(v) == 1 ? v.pixel(row.x0, next) : nullptr;
        };
        prefetch.rows[0] = ahead(intensity);
        prefetch.rows[1] = ahead(mask);
        prefetch.rows[2] = ahead(albedo);
        prefetch.out =
            out_stride == 4 && row.y + 1 < region.y1 ? normals.pixel(row.x0, row.y + 1) : nullptr;
        normal_row(f, row, normals.pixel(row.x0, row.y), out_stride, prefetch);
      });
}

}  // namespace crease
