// SPDX-License-Identifier: Apache-2.0
#include "nodes/shape_from_shading.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

#include <fmt/format.h>

#include "nodes/gradient_rows.h"
#include "nodes/light_direction.h"

namespace crease {
namespace {

bool finite(float v) {
  return std::abs(v) <= std::numeric_limits<float>::max();
}

// The formula's constants, in the form the row loops use.
struct Formula {
  float imin, inverse_range, saturation;
  float sx, sy, sz;  // S
  // The tilt direction of flat pixels: the view's, off the light (unit). When the light is
  // frontal there is none: any unit vector stands in, and only flat pixels facing S (C = 1) are
  // valid. flat_c_min is the C from which a flat pixel is valid: −∞, or 1 without a prior.
  float px, py, pz;
  float flat_c_min;
  // flat_gradient on |G|·(Imax − Imin), squared: the loops work on the unscaled gradient.
  float flat_squared;
};

// Channel 0 of the gradient's rows: the intensity divided by the albedo, or Imin where the pixel
// carries no subject (masked out, not finite, albedo not positive). Channel 1: 1 where the pixel
// gets a normal, also not in shadow (I/albedo ≤ Imin) or clipped (I ≥ saturation); else 0.
// Strides in floats; kPacked: all are 1, which makes the loads vector loads.
template <bool kMask, bool kAlbedo, bool kPacked>
void shade_row(const Formula& formula, const float* intensity, std::ptrdiff_t intensity_stride,
               const float* mask, std::ptrdiff_t mask_stride, const float* albedo,
               std::ptrdiff_t albedo_stride, int width, float* shading, float* lit) {
  const Formula f = formula;  // a copy, which the stores cannot alias: held in registers
  const std::ptrdiff_t is = kPacked ? 1 : intensity_stride, ms = kPacked ? 1 : mask_stride,
                       as = kPacked ? 1 : albedo_stride;
  for (int x = 0; x < width; ++x) {
    const float i = intensity[x * is];
    const float a = kAlbedo ? albedo[x * as] : 1.0f;
    const float s = kAlbedo ? i / a : i;
    const bool inside = !kMask || mask[x * ms] > 0.5f;
    const bool usable = inside & finite(i) & (a > 0) & finite(s);
    shading[x] = usable ? s : f.imin;
    lit[x] = usable & (i < f.saturation) & (s > f.imin) ? 1.0f : 0.0f;
  }
}

// The normals of one row, into four rows of x, y, z and validity. Every value is computed for
// every pixel and the invalid ones selected away: no branches. (__restrict: the rows are distinct,
// which spares the vector loop more run-time overlap checks than GCC makes.)
void normal_row(const Formula& formula, const float* __restrict shading,
                const float* __restrict lit, const float* __restrict gx, const float* __restrict gy,
                int width, float* const* normal) {
  const Formula f = formula;
  float* __restrict nx = normal[0];
  float* __restrict ny = normal[1];
  float* __restrict nz = normal[2];
  float* __restrict valid = normal[3];
  for (int x = 0; x < width; ++x) {
    const float unclamped = (shading[x] - f.imin) * f.inverse_range;
    const float c = std::min(unclamped, 1.0f);
    // The tilt t = −G·(Imax − Imin) = (∇I·S) S − ∇I, ∇I = (gx, gy, 0); or, where the image is
    // flat, the prior. One square root gives both the sine and t's normalisation:
    // N = C·S + sqrt((1 − C²) / |t|²)·t. (C = 1 gives N = S exactly.)
    const float along = gx[x] * f.sx + gy[x] * f.sy;
    const float ox = along * f.sx - gx[x], oy = along * f.sy - gy[x], oz = along * f.sz;
    const float length_squared = ox * ox + oy * oy + oz * oz;
    const bool tilted = length_squared > f.flat_squared;
    const float tx = tilted ? ox : f.px, ty = tilted ? oy : f.py, tz = tilted ? oz : f.pz;
    const float scale = std::sqrt((1.0f - c * c) / (tilted ? length_squared : 1.0f));
    const bool ok = (lit[x] > 0) & (tilted | (unclamped >= f.flat_c_min));
    nx[x] = ok ? c * f.sx + scale * tx : 0.0f;
    ny[x] = ok ? c * f.sy + scale * ty : 0.0f;
    nz[x] = ok ? c * f.sz + scale * tz : 0.0f;
    valid[x] = ok ? 1.0f : 0.0f;
  }
}

// Four rows interleaved into pixels `stride` floats apart (kStride > 0 fixes it, and the loop
// becomes vector loads, shuffles and stores).
template <int kStride>
void store_pixels(const float* const* rows, int width, float* out, std::ptrdiff_t stride) {
  const std::ptrdiff_t step = kStride > 0 ? kStride : stride;
  const float* r0 = rows[0];
  const float* r1 = rows[1];
  const float* r2 = rows[2];
  const float* r3 = rows[3];
  for (int x = 0; x < width; ++x) {
    float* p = out + x * step;
    p[0] = r0[x];
    p[1] = r1[x];
    p[2] = r2[x];
    p[3] = r3[x];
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
  if (!(options.gradient.sigma >= 0) || !std::isfinite(options.gradient.sigma))
    throw_bad_input(
        "shape_from_shading: the gradient's Gaussian sigma must be a finite number ≥ 0");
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

  Formula f{};
  f.imin = options.imin;
  const float range = options.imax - options.imin;
  f.inverse_range = 1.0f / range;
  f.saturation = options.saturation;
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
  stream_gradient(
      options.gradient, intensity.bounds(), region, 2, 4,
      [&](int y, int x0, int x1, float* const* rows) {
        const float* i = intensity.pixel(x0, y);
        const float* m = mask.empty() ? nullptr : mask.pixel(x0, y);
        const float* a = albedo.empty() ? nullptr : albedo.pixel(x0, y);
        const std::ptrdiff_t is = stride(intensity), ms = m ? stride(mask) : 1,
                             as = a ? stride(albedo) : 1;
        const auto run = [&](auto with_mask, auto with_albedo) {
          if (is == 1 && ms == 1 && as == 1)
            shade_row<with_mask(), with_albedo(), true>(f, i, is, m, ms, a, as, x1 - x0, rows[0],
                                                        rows[1]);
          else
            shade_row<with_mask(), with_albedo(), false>(f, i, is, m, ms, a, as, x1 - x0, rows[0],
                                                         rows[1]);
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
        constexpr int kChunk = 64;
        for (int x0 = row.x0; x0 < row.x1; x0 += kChunk) {
          const int j = x0 - row.x0, width = std::min(kChunk, row.x1 - x0);
          normal_row(f, row.channels[0] + j, row.channels[1] + j, row.gx + j, row.gy + j, width,
                     row.scratch);
          float* out = normals.pixel(x0, row.y);
          if (out_stride == 4)
            store_pixels<4>(row.scratch, width, out, out_stride);
          else
            store_pixels<0>(row.scratch, width, out, out_stride);
        }
      });
}

}  // namespace crease
